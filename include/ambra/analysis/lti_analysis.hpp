#pragma once

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "ambra/analysis/root.hpp"
#include "ambra/lti/hinf_norm.hpp"
#include "ambra/lti/margins.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/lti_model.hpp"

namespace ambra::analysis {

/// Options of analyze_lti().
struct LtiAnalysisOptions {
  lti::HinfNormOptions hinf;             ///< passed to lti::hinf_norm()
  double zero_tolerance = 1e-10;         ///< rank tolerance of lti::transmission_zeros()
  double realization_tolerance = 1e-10;  ///< rank tolerance of lti::to_state_space()
  bool compute_margins = true;           ///< SISO only: margins of the system as a loop L

  /// Throws std::invalid_argument naming the field: hinf valid, zero_tolerance and
  /// realization_tolerance finite and in (0, 1).
  void validate() const;
};

/// A frequency [rad/s] with the same in Hz, for reporting.
struct Frequency {
  double rad_s = 0.0;
  double hz = 0.0;  ///< rad_s / 2π; ±∞ carried through
};

/// SISO margins of the system taken as loop transfer function L under negative feedback
/// u = r - y, i.e. closed loop 1/(1 + L).
struct LoopMargins {
  lti::StabilityMargins margins;
  /// Poles of the closed loop L/(1 + L) [rad/s]: the eigenvalues of its state space.
  std::vector<Root> closed_loop_poles;
  /// The closed loop's verdict from those eigenvalues (lti::imaginary_axis_band() of its A).
  lti::StabilityVerdict closed_loop_stability = lti::StabilityVerdict::kUnstable;
  /// The two routes agree: margins.closed_loop_stable (roots of d + n) says stable exactly when
  /// the eigenvalues do. A marginal closed loop agrees with either; when this is false the
  /// verdict is inconclusive.
  bool consistent = true;
  /// Peak of the sensitivity ‖S‖∞ = 1/modulus margin [-]; +∞ when the modulus margin is 0.
  double sensitivity_peak = 0.0;
};

/// Result of analyze_lti(): numbers only, SI units, frequencies also in Hz.
struct LtiAnalysis {
  std::string name;
  std::string description;
  std::string source;                  ///< file the system was read from
  std::vector<std::string> overrides;  ///< --set assignments applied
  std::string form;                    ///< "state_space" or "transfer_function"
  /// Number of states: of the system as written for a state-space file, of the minimal
  /// realization for a transfer function.
  int order = 0;
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::vector<Root> poles;               ///< eigenvalues of A, sorted as lti::poles()
  std::vector<Root> transmission_zeros;  ///< finite transmission zeros
  /// The poles' verdict: lti::classify_poles() with lti::imaginary_axis_band() of A.
  lti::StabilityVerdict stability = lti::StabilityVerdict::kUnstable;
  bool stable = false;  ///< stability is kStable: every pole has Re λ < -band

  enum class DcGainStatus { kOk, kPoleAtOrigin };
  DcGainStatus dc_gain_status = DcGainStatus::kOk;
  /// G(0), outputs × inputs, in output units per input unit; empty unless kOk. A transfer
  /// function's comes from its channels (n_ij(0)/d_ij(0) once common powers of s cancel, exact to
  /// rounding entry by entry); a state space's is D − C A⁻¹ B (lti::dc_gain()).
  Eigen::MatrixXd dc_gain;

  lti::HinfNorm::Status hinf_status = lti::HinfNorm::Status::kOk;
  double hinf_norm = 0.0;  ///< ‖G‖∞ [output/input]; +∞ when unstable
  Frequency hinf_peak;     ///< where the peak is attained; +∞ when approached as ω → ∞
  int hinf_iterations = 0;

  enum class LoopStatus {
    kOk,            ///< loop holds the margins
    kNotSiso,       ///< margins are defined here for SISO systems only
    kNotRequested,  ///< LtiAnalysisOptions::compute_margins was false
    kNotWellPosed,  ///< D = -1: 1 + L(∞) = 0, the closed loop does not exist
  };
  LoopStatus loop_status = LoopStatus::kOk;
  /// Present when loop_status is kOk.
  std::optional<LoopMargins> loop;
};

/// Analyzes the system of `model`: poles with ω_n and ζ, transmission zeros, stability, DC gain,
/// H∞ norm and peak frequency (not computed when unstable), and for SISO systems the stability
/// margins of the system as a loop transfer function (lti::stability_margins). Throws
/// std::invalid_argument from the LTI layer only if the model is inconsistent, which
/// io::read_lti_file() already rules out.
LtiAnalysis analyze_lti(const models::LtiModel& model, const LtiAnalysisOptions& options = {});

}  // namespace ambra::analysis
