// The scenario registry (one row per Kind: scenario.hpp, Scenario), the suites' case lists and
// the small public functions of suites.hpp that time a case to its bed.
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/verification/expectations.hpp"

#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "internal.hpp"
#include "scenario.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>


namespace fluidbed::verification {

namespace detail {

/// `t` moved later to `t_min` in whole sampling intervals (a window keeps its place among
/// the samples); never earlier.
double later_by_intervals(double t, double t_min, double interval) {
  return t_min > t ? t + interval * std::ceil((t_min - t) / interval) : t;
}

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> table{
      {Kind::column, "step-change", inlet_step, true, false, nullptr,
       [](const Analysis& a) { return analyse_column(a.spec, a.d, a.bed, a.extra_reason); },
       nullptr, timed_column},
      {Kind::regime, "regime", inlet_fixed, false, true, nullptr,
       [](const Analysis& a) { return analyse_regime(a.spec, a.d, a.bed, a.extra_reason); },
       nullptr, timed_regime},
      {Kind::rain_down, "rain-down", inlet_packing_plug, false, false, rain_down_hooks,
       [](const Analysis& a) { return analyse_rain_down(a.spec, a.d, a.closure, a.m, a.s, a.extra); },
       nullptr, nullptr},
      {Kind::extreme, "extremes", inlet_fixed, false, false, nullptr, nullptr,
       [](const CaseSpec& spec, const std::string& dir, const CaseOptions& o) {
         return run_extreme_case(spec, dir, o.closure);
       },
       nullptr},
      {Kind::fluidization_curve, "fluidization-curve", inlet_closed, true, false, curve_hooks,
       [](const Analysis& a) {
         return analyse_curve(a.spec, a.d, a.closure, a.m, a.s, a.extra_reason);
       },
       nullptr, timed_curve},
  };
  return table;
}

const Scenario& scenario(Kind kind) {
  for (const auto& sc : scenarios())
    if (sc.kind == kind) return sc;
  throw std::logic_error("suites: no scenario registered for this Kind");
}

void scenario_inlet(const CaseSpec& spec, scene::Scene& s) { scenario(spec.kind).inlet(spec, s); }

}  // namespace detail

using namespace detail;

double height_change(double H0, double eps_a, double eps_b) {
  return H0 * ((1 - eps_a) / (1 - eps_b) - 1);  // the particle volume H (1 - eps) conserved
}

double fill_time(double H0, double eps_a, double eps_b, double u_a, double u_b) {
  return height_change(H0, eps_a, eps_b) / (u_b - u_a);  // Eq. (7): dH/dt = u_b - u_a
}

// The fill margin: the fill ends when Eq. (7)'s front from the distributor reaches the surface,
// then the bed settles onto its new state. The quick suite's beds reached their plateau at
// 1.08 (Ergun, glass column: 4.4 s of 4.09) and 1.15 (Beetstra, alumina 2D bed: 0.33 s of 0.29)
// times fill_time, so CaseSpec::fill_margin = 1.25 starts every window on the new state.

CaseSpec timed_to_bed(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                      double eps_start) {
  const auto timed = scenario(spec.kind).timed;
  return timed && spec.fill_margin > 0 ? timed(spec, bed, H0, eps_start) : spec;
}

const char* scenario_name(Kind kind) { return scenario(kind).name; }

std::vector<CaseSpec> suite_cases(const std::string& suite) {
  std::vector<CaseSpec> cases;
  if (suite == "quick") cases = quick_cases();
  else if (suite == "paper") cases = paper_cases();
  else if (suite == "trade") cases = trade_cases();
  else if (suite == "extremes") cases = extreme_cases();
  else if (suite == "rain-down-study") cases = rain_down_study_cases();
  else
    throw std::invalid_argument("suite = '" + suite +
                                "' is unknown; allowed: quick, paper, trade, extremes, rain-down-study");
  // The expected outcomes other than a pass are data (verification/gold/expectations.json).
  for (CaseSpec& c : cases) c.expected = expectations_for(suite, c.name);
  return cases;
}

}  // namespace fluidbed::verification
