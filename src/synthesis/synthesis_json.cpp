#include <complex>

#include "ambra/analysis/root.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/synthesis/bearing_synthesis.hpp"
#include "ambra/synthesis/hinf_synthesis.hpp"

namespace ambra::synthesis {

namespace {

using analysis::json_matrix;
using analysis::json_number;

}  // namespace

nlohmann::json state_space_json(const lti::StateSpace& g) {
  nlohmann::json poles = nlohmann::json::array();
  for (const std::complex<double>& p : lti::poles(g)) {
    poles.push_back({json_number(p.real()), json_number(p.imag())});
  }
  return {{"order", g.num_states()}, {"inputs", g.input_names()}, {"outputs", g.output_names()},
          {"a", json_matrix(g.a())}, {"b", json_matrix(g.b())},   {"c", json_matrix(g.c())},
          {"d", json_matrix(g.d())}, {"poles_rad_s", poles}};
}

nlohmann::json to_json(const HinfSynthesisResult& r) {
  const RankConditions& rc = r.rank_conditions;
  nlohmann::json trials = nlohmann::json::array();
  for (const GammaTrial& t : r.trials) {
    trials.push_back(
        {{"gamma", json_number(t.gamma)}, {"admissible", t.admissible}, {"outcome", t.outcome}});
  }
  nlohmann::json j = {
      {"status", status_name(r.status)},
      {"rank_conditions",
       {{"d12_full_column_rank", rc.d12_full_column_rank},
        {"d12_relative_min_singular_value", json_number(rc.d12_min_singular_value)},
        {"d21_full_row_rank", rc.d21_full_row_rank},
        {"d21_relative_min_singular_value", json_number(rc.d21_min_singular_value)},
        {"control_no_axis_zeros", rc.control_no_axis_zeros},
        {"control_axis_zero_distance", json_number(rc.control_axis_zero_distance)},
        {"measurement_no_axis_zeros", rc.measurement_no_axis_zeros},
        {"measurement_axis_zero_distance", json_number(rc.measurement_axis_zero_distance)},
        {"failures", rc.failures()}}},
      {"trials", trials}};
  if (r.status == HinfSynthesisResult::Status::kOk) {
    j["gamma"] = json_number(r.gamma);
    j["gamma_infeasible"] = json_number(r.gamma_infeasible);
    j["closed_loop_norm"] = json_number(r.closed_loop_norm);
    j["closed_loop_spectral_abscissa_1_s"] = json_number(r.closed_loop_spectral_abscissa);
    j["rcond"] = {{"control", json_number(r.rcond[0])},
                  {"measurement", json_number(r.rcond[1])},
                  {"x_riccati", json_number(r.rcond[2])},
                  {"y_riccati", json_number(r.rcond[3])}};
    j["controller"] = state_space_json(r.controller);
  }
  return j;
}

nlohmann::json to_json(const BearingSynthesisResult& r) {
  nlohmann::json j = {{"configuration", configuration_name(r.options.configuration)},
                      {"minimize", target_name(r.options.target)},
                      {"control_weight", json_number(r.options.control_weight)},
                      {"p0_rad_s", json_number(r.pole_zero.p0_rad_s)},
                      {"z0_rad_s", json_number(r.pole_zero.z0_rad_s)},
                      {"unconstrained_bound", json_number(r.unconstrained_bound)},
                      {"status", status_name(r.hinf.status)},
                      {"synthesis", to_json(r.hinf)}};
  if (r.hinf.status != HinfSynthesisResult::Status::kOk) return j;
  j["achieved"] = json_number(r.achieved);
  j["bound"] = json_number(std::max(r.unconstrained_bound, r.constrained_bound.value_or(0.0)));
  j["bound_respected"] = r.bound_respected;
  j["theorem"] = r.theorem;
  j["constrained_bound"] =
      r.constrained_bound ? json_number(*r.constrained_bound) : nlohmann::json();
  if (r.measured) {
    const auto& c = r.measured->constraint;
    j["constraint"] = {{"wc_rad_s", json_number(c.bandwidth_rad_s)},
                       {"rho", json_number(c.level)},
                       {"k", c.relative_degree},
                       {"t_bandwidth_rad_s", json_number(r.measured->t_bandwidth_rad_s)},
                       {"points_per_decade", r.measured->points_per_decade}};
  } else {
    j["constraint"] = nullptr;
  }
  j["loop"] = {{"stable", r.loop.stable},
               {"sensitivity_peak", json_number(r.loop.sensitivity)},
               {"sensitivity_peak_rad_s", json_number(r.loop.sensitivity_peak_rad_s)},
               {"complementary_peak", json_number(r.loop.complementary)},
               {"complementary_peak_rad_s", json_number(r.loop.complementary_peak_rad_s)},
               {"control_sensitivity_peak", json_number(r.loop.control_sensitivity)}};
  j["controller"] = state_space_json(r.controller);
  return j;
}

}  // namespace ambra::synthesis
