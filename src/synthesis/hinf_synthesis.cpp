#include "ambra/synthesis/hinf_synthesis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "ambra/lti/balancing.hpp"
#include "ambra/lti/hinf_norm.hpp"
#include "ambra/lti/model_reduction.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/slicot.hpp"

namespace ambra::synthesis {

namespace {

using Eigen::MatrixXd;

using numerics::kInf;

// The γ-iteration gives up above this γ: a plant needing more is, to working precision, not
// stabilizable with a bounded closed loop (or so badly scaled that the answer means nothing).
constexpr double kGammaCeiling = 1e12;

std::vector<std::string> slice(const std::vector<std::string>& names, int first, int count) {
  return {names.begin() + first, names.begin() + first + count};
}

double relative_min_singular_value(const MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  const Eigen::VectorXd s = Eigen::JacobiSVD<MatrixXd>(m).singularValues();
  const double smax = s(0);
  if (smax == 0.0) return 0.0;
  return s(s.size() - 1) / smax;
}

double axis_zero_distance(const MatrixXd& a, const MatrixXd& b, const MatrixXd& c,
                          const MatrixXd& d) {
  double distance = kInf;
  for (const std::complex<double>& z : lti::transmission_zeros(lti::StateSpace(a, b, c, d))) {
    distance = std::min(distance, std::abs(z.real()) / std::max(1.0, std::abs(z)));
  }
  return distance;
}

std::string sb10fd_diagnosis(int info) {
  switch (info) {
    case 1:
      return "[A - jwI, B2; C1, D12] lost column rank (SB10FD info 1)";
    case 2:
      return "[A - jwI, B1; C2, D21] lost row rank (SB10FD info 2)";
    case 3:
      return "D12 not of full column rank (SB10FD info 3)";
    case 4:
      return "D21 not of full row rank (SB10FD info 4)";
    case 5:
      return "SVD did not converge (SB10FD info 5)";
    case 6:
      return "gamma too small: controller not admissible (SB10FD info 6)";
    case 7:
      return "X-Riccati equation not solved: gamma too small or ill-conditioned (info 7)";
    case 8:
      return "Y-Riccati equation not solved: gamma too small or ill-conditioned (info 8)";
    case 9:
      return "I - D22 DK singular (SB10FD info 9)";
    default:
      return "SB10FD info " + std::to_string(info);
  }
}

// Geometric mean of the smallest and largest nonzero |λ(A)|: the centre of the plant's band on
// a log scale (1 when every eigenvalue is zero).
double natural_frequency_scale(const MatrixXd& a) {
  const Eigen::VectorXcd ev = a.eigenvalues();
  double lo = INFINITY, hi = 0.0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    const double m = std::abs(ev(i));
    if (m > 1e-12 * std::max(1.0, a.norm())) {
      lo = std::min(lo, m);
      hi = std::max(hi, m);
    }
  }
  return hi > 0.0 ? std::sqrt(lo * hi) : 1.0;
}

struct Attempt {
  bool admissible = false;
  bool infeasible = false;  // SB10FD's existence conditions fail (info 6, 7, 8)
  std::string outcome;
  lti::StateSpace controller = lti::StateSpace::Gain(MatrixXd::Zero(1, 1));
  lti::StateSpace closed_loop = lti::StateSpace::Gain(MatrixXd::Zero(1, 1));
  double norm = kInf;
  double abscissa = kInf;
  double rcond[4] = {0.0, 0.0, 0.0, 0.0};
};

// One SB10FD call at γ on the (state-balanced) plant, followed by ambra's own checks.
class SuboptimalSolver {
 public:
  SuboptimalSolver(const GeneralizedPlant& plant, const HinfSynthesisOptions& options)
      : plant_(plant), options_(options) {
    a_ = plant.system.a();
    b_ = plant.system.b();
    c_ = plant.system.c();
    lti::balance_states_with_io(a_, b_, c_);
    balanced_ =
        GeneralizedPlant{lti::StateSpace(a_, b_, c_, plant.system.d(), plant.system.input_names(),
                                         plant.system.output_names()),
                         plant.num_controls, plant.num_measurements};
    // Time scaling s = ω0 s': the Riccati equations are solved for A/ω0, B/ω0 (norms unchanged),
    // which keeps X and Y on the scale of the plant's own dynamics.
    w0_ = options.frequency_scale_rad_s > 0.0 ? options.frequency_scale_rad_s
                                              : natural_frequency_scale(a_);
    a_ /= w0_;
    b_ /= w0_;
  }

  Attempt solve(double gamma) const {
    Attempt r;
    const int n = plant_.system.num_states(), m = plant_.system.num_inputs(),
              np = plant_.system.num_outputs(), ncon = plant_.num_controls,
              nmeas = plant_.num_measurements;
    MatrixXd a = a_, b = b_, c = c_, d = plant_.system.d();
    MatrixXd ak(n, n), bk(n, nmeas), ck(ncon, n), dk(ncon, nmeas);
    const int q = std::max({m - ncon, ncon, np - nmeas, nmeas});
    // SB10FD's documented upper bound on the workspace it needs (Q = max(M1, M2, NP1, NP2)),
    // doubled for blocked LAPACK calls.
    const int inner = std::max(
        {1, 4 * q * q + std::max(2 * q, 3 * n * n + std::max(2 * n * q, 10 * n * n + 12 * n + 5)),
         q * (3 * n + 3 * q + std::max(2 * n, 4 * q + std::max(n, q)))});
    const int ldwork = 2 * (2 * q * (3 * q + 2 * n) +
                            std::max({1, (n + q) * (n + q + 6), q * (q + std::max({n, q, 5}) + 1),
                                      2 * n * (n + 2 * q) + inner}));
    std::vector<int> iwork(
        static_cast<std::size_t>(std::max(2 * std::max({n, m - ncon, np - nmeas, ncon}), n * n)) +
        8);
    std::vector<double> dwork(static_cast<std::size_t>(ldwork));
    std::vector<int> bwork(static_cast<std::size_t>(2 * n));
    const double tol = 0.0;  // SB10PD's default √ε
    int info = 0;
    const int lda = std::max(1, n), ldc = std::max(1, np), ldck = std::max(1, ncon);
    sb10fd_(&n, &m, &np, &ncon, &nmeas, &gamma, a.data(), &lda, b.data(), &lda, c.data(), &ldc,
            d.data(), &ldc, ak.data(), &lda, bk.data(), &lda, ck.data(), &ldck, dk.data(), &ldck,
            r.rcond, &tol, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info);
    if (info < 0) std::abort();  // an argument ambra built is wrong: a broken invariant
    if (info > 0) {
      r.outcome = sb10fd_diagnosis(info);
      r.infeasible = info >= 6 && info <= 8;
      return r;
    }
    if (!ak.allFinite() || !bk.allFinite() || !ck.allFinite() || !dk.allFinite()) {
      r.outcome = "controller has non-finite entries";
      return r;
    }
    ak *= w0_;
    bk *= w0_;
    r.controller =
        lti::StateSpace(ak, bk, ck, dk, slice(plant_.system.output_names(), np - nmeas, nmeas),
                        slice(plant_.system.input_names(), m - ncon, ncon));
    try {
      r.closed_loop = close_loop(balanced_, r.controller);
    } catch (const std::invalid_argument&) {
      r.outcome = "closed loop not well posed";
      return r;
    }
    r.abscissa = -kInf;
    bool stable = true;
    for (const std::complex<double>& p : lti::poles(r.closed_loop)) {
      r.abscissa = std::max(r.abscissa, p.real());
      if (p.real() >= -options_.stability_margin * std::max(1.0, std::abs(p))) stable = false;
    }
    if (!stable) {
      r.outcome = "closed loop not internally stable";
      return r;
    }
    const lti::HinfNorm norm = lti::hinf_norm(r.closed_loop);
    r.norm = norm.value;
    if (norm.status == lti::HinfNorm::Status::kUnstable) {
      r.outcome = "closed loop not internally stable";
      return r;
    }
    if (norm.value > gamma * (1.0 + options_.norm_tolerance)) {
      r.outcome = "closed-loop norm " + std::to_string(norm.value) + " above gamma";
      return r;
    }
    r.admissible = true;
    r.outcome = "admissible";
    return r;
  }

 private:
  const GeneralizedPlant& plant_;
  const HinfSynthesisOptions& options_;
  MatrixXd a_, b_, c_;
  GeneralizedPlant balanced_;
  double w0_ = 1.0;
};

// The refused γ of the trials, each as what it is: shown infeasible by SB10FD's existence
// conditions, or only not reached (a controller ambra's checks rejected).
HinfSynthesisResult classify_refused(HinfSynthesisResult result) {
  for (const GammaTrial& t : result.trials) {
    if (t.admissible) continue;
    if (t.infeasible) {
      result.gamma_infeasible = std::max(result.gamma_infeasible, t.gamma);
    }
  }
  for (const GammaTrial& t : result.trials) {
    if (!t.admissible && !t.infeasible && t.gamma > result.gamma_infeasible) {
      result.gamma_not_reached = std::max(result.gamma_not_reached, t.gamma);
    }
  }
  return result;
}

void take(HinfSynthesisResult& result, Attempt&& attempt, double gamma) {
  result.status = HinfSynthesisResult::Status::kOk;
  result.gamma = gamma;
  result.controller = std::move(attempt.controller);
  result.closed_loop = std::move(attempt.closed_loop);
  result.closed_loop_norm = attempt.norm;
  result.closed_loop_spectral_abscissa = attempt.abscissa;
  std::copy(std::begin(attempt.rcond), std::end(attempt.rcond), result.rcond);
}

}  // namespace

void GeneralizedPlant::validate() const {
  const int nu = num_controls, ny = num_measurements;
  if (system.num_states() < 1) {
    throw std::invalid_argument(
        "generalized plant: it has no states; H-infinity synthesis by "
        "SB10FD needs a dynamic plant");
  }
  if (nu < 1 || nu >= system.num_inputs()) {
    throw std::invalid_argument("generalized plant: num_controls = " + std::to_string(nu) +
                                " must be in [1, " + std::to_string(system.num_inputs() - 1) +
                                "] (at least one exogenous input must remain)");
  }
  if (ny < 1 || ny >= system.num_outputs()) {
    throw std::invalid_argument("generalized plant: num_measurements = " + std::to_string(ny) +
                                " must be in [1, " + std::to_string(system.num_outputs() - 1) +
                                "] (at least one performance output must remain)");
  }
  if (num_exogenous() < ny) {
    throw std::invalid_argument("generalized plant: " + std::to_string(num_exogenous()) +
                                " exogenous inputs cannot make D21 of full row rank " +
                                std::to_string(ny) + " (add measurement noise inputs)");
  }
  if (num_performance() < nu) {
    throw std::invalid_argument("generalized plant: " + std::to_string(num_performance()) +
                                " performance outputs cannot make D12 of full column rank " +
                                std::to_string(nu) + " (weight the controls)");
  }
}

lti::StateSpace close_loop(const GeneralizedPlant& plant, const lti::StateSpace& k) {
  plant.validate();
  const lti::StateSpace& p = plant.system;
  const int n = p.num_states(), nw = plant.num_exogenous(), nz = plant.num_performance(),
            nu = plant.num_controls, ny = plant.num_measurements, nk = k.num_states();
  if (k.num_inputs() != ny || k.num_outputs() != nu) {
    throw std::invalid_argument(
        "close_loop: the controller maps " + std::to_string(k.num_inputs()) + " inputs to " +
        std::to_string(k.num_outputs()) + " outputs; the plant has " + std::to_string(ny) +
        " measurements and " + std::to_string(nu) + " controls");
  }
  const MatrixXd a = p.a(), b1 = p.b().leftCols(nw), b2 = p.b().rightCols(nu);
  const MatrixXd c1 = p.c().topRows(nz), c2 = p.c().bottomRows(ny);
  const MatrixXd d11 = p.d().topLeftCorner(nz, nw), d12 = p.d().topRightCorner(nz, nu);
  const MatrixXd d21 = p.d().bottomLeftCorner(ny, nw), d22 = p.d().bottomRightCorner(ny, nu);
  // u = Ck xk + Dk y, y = C2 x + D21 w + D22 u  =>  (I - Dk D22) u = Dk C2 x + Ck xk + Dk D21 w.
  const MatrixXd lhs = MatrixXd::Identity(nu, nu) - k.d() * d22;
  Eigen::FullPivLU<MatrixXd> lu(lhs);
  if (!lu.isInvertible() || lu.rcond() < 1e-12) {
    throw std::invalid_argument("close_loop: I - D_K D22 is singular; the loop is not well posed");
  }
  const MatrixXd ux = lu.solve(k.d() * c2), uk = lu.solve(k.c()), uw = lu.solve(k.d() * d21);
  const MatrixXd yx = c2 + d22 * ux, yk = d22 * uk, yw = d21 + d22 * uw;
  MatrixXd acl(n + nk, n + nk), bcl(n + nk, nw), ccl(nz, n + nk);
  acl << a + b2 * ux, b2 * uk, k.b() * yx, k.a() + k.b() * yk;
  bcl << b1 + b2 * uw, k.b() * yw;
  ccl << c1 + d12 * ux, d12 * uk;
  const MatrixXd dcl = d11 + d12 * uw;
  return lti::StateSpace(acl, bcl, ccl, dcl, slice(p.input_names(), 0, nw),
                         slice(p.output_names(), 0, nz));
}

std::vector<std::string> RankConditions::failures() const {
  std::vector<std::string> f;
  if (!d12_full_column_rank) {
    f.push_back(
        "D12 (performance outputs by controls) is not of full column rank: weight every "
        "control in z (e.g. a small constant weight on K S)");
  }
  if (!d21_full_row_rank) {
    f.push_back(
        "D21 (measurements by exogenous inputs) is not of full row rank: let every "
        "measurement see noise or a disturbance directly");
  }
  if (!control_no_axis_zeros) {
    f.push_back(
        "(A, B2, C1, D12) has an invariant zero on the imaginary axis (A3): an undamped "
        "pole or zero of the plant or a weight with a pole on the axis (move it off)");
  }
  if (!measurement_no_axis_zeros) {
    f.push_back(
        "(A, B1, C2, D21) has an invariant zero on the imaginary axis (A4): an undamped "
        "pole or zero of the plant or a weight with a pole on the axis (move it off)");
  }
  return f;
}

RankConditions check_rank_conditions(const GeneralizedPlant& plant, double tolerance) {
  plant.validate();
  const lti::StateSpace& p = plant.system;
  const int nw = plant.num_exogenous(), nz = plant.num_performance(), nu = plant.num_controls,
            ny = plant.num_measurements;
  RankConditions r;
  const MatrixXd d12 = p.d().topRightCorner(nz, nu), d21 = p.d().bottomLeftCorner(ny, nw);
  r.d12_min_singular_value = relative_min_singular_value(d12);
  r.d21_min_singular_value = relative_min_singular_value(d21.transpose());
  r.d12_full_column_rank = r.d12_min_singular_value > tolerance;
  r.d21_full_row_rank = r.d21_min_singular_value > tolerance;
  r.control_axis_zero_distance =
      axis_zero_distance(p.a(), p.b().rightCols(nu), p.c().topRows(nz), d12);
  r.measurement_axis_zero_distance =
      axis_zero_distance(p.a(), p.b().leftCols(nw), p.c().bottomRows(ny), d21);
  r.control_no_axis_zeros = r.control_axis_zero_distance > tolerance;
  r.measurement_no_axis_zeros = r.measurement_axis_zero_distance > tolerance;
  return r;
}

void HinfSynthesisOptions::validate() const {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("H-infinity synthesis options: " + what);
  };
  if (!std::isfinite(gamma) || gamma < 0.0) bad("gamma must be finite and >= 0");
  if (!gamma_iteration && gamma <= 0.0) bad("sub-optimal synthesis needs gamma > 0");
  if (!std::isfinite(gamma_min) || gamma_min < 0.0) bad("gamma_min must be finite and >= 0");
  if (!std::isfinite(gamma_max) || (gamma_max > 0.0 && gamma_max <= gamma_min)) {
    bad("gamma_max must be > gamma_min (or <= 0 to search for it)");
  }
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0)) {
    bad("relative_tolerance must be in (0, 1)");
  }
  if (max_iterations < 1) bad("max_iterations must be >= 1");
  if (!std::isfinite(frequency_scale_rad_s) || frequency_scale_rad_s < 0.0) {
    bad("frequency_scale_rad_s must be finite and >= 0 (0 = automatic)");
  }
  if (!(stability_margin >= 0.0) || !(norm_tolerance >= 0.0)) {
    bad("stability_margin and norm_tolerance must be >= 0");
  }
}

ReducedController reduce_controller(const GeneralizedPlant& plant, const lti::StateSpace& k,
                                    int order) {
  ReducedController r;
  const lti::BalancedTruncation t = lti::balanced_truncation(k, order);
  r.controller = t.reduced;
  r.hankel_singular_values = t.hankel_singular_values;
  const lti::StateSpace cl = close_loop(plant, r.controller);
  r.closed_loop_stable = lti::is_stable(cl);
  r.closed_loop_norm = r.closed_loop_stable ? lti::hinf_norm(cl).value : kInf;
  return r;
}

HinfSynthesisResult synthesize_hinf(const GeneralizedPlant& plant,
                                    const HinfSynthesisOptions& options) {
  plant.validate();
  options.validate();
  HinfSynthesisResult result;
  result.rank_conditions = check_rank_conditions(plant);
  if (!result.rank_conditions.satisfied()) {
    result.status = HinfSynthesisResult::Status::kRankConditionsFailed;
    return result;
  }
  const SuboptimalSolver solver(plant, options);
  const auto trial = [&](double gamma) {
    Attempt a = solver.solve(gamma);
    result.trials.push_back({gamma, a.admissible, a.infeasible, a.outcome});
    return a;
  };

  if (!options.gamma_iteration) {
    Attempt a = trial(options.gamma);
    if (a.admissible) take(result, std::move(a), options.gamma);
    return classify_refused(std::move(result));
  }

  double lo = options.gamma_min, hi = 0.0;
  int iterations = 0;
  if (options.gamma_max > 0.0) {
    Attempt a = trial(options.gamma_max);
    ++iterations;
    if (!a.admissible) return classify_refused(std::move(result));
    hi = options.gamma_max;
    take(result, std::move(a), hi);
  } else {
    for (double g = std::max(1.0, 2.0 * lo); g <= kGammaCeiling; g *= 4.0) {
      Attempt a = trial(g);
      ++iterations;
      if (a.admissible) {
        hi = g;
        take(result, std::move(a), g);
        break;
      }
      lo = g;
    }
    if (hi == 0.0) return classify_refused(std::move(result));
  }
  while (iterations < options.max_iterations && hi - lo > options.relative_tolerance * hi &&
         hi > 1e-12) {
    // Geometric steps while the bracket spans more than a factor 2 (or starts at 0), then
    // bisection: γ_opt may be anywhere over many decades when no bracket was given.
    const double mid =
        lo <= 0.0 ? hi / 4.0 : (hi > 2.0 * lo ? std::sqrt(hi * lo) : 0.5 * (hi + lo));
    Attempt a = trial(mid);
    ++iterations;
    if (a.admissible) {
      hi = mid;
      take(result, std::move(a), mid);
    } else {
      lo = mid;
    }
  }
  return classify_refused(std::move(result));
}

}  // namespace ambra::synthesis
