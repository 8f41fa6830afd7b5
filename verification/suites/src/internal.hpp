#pragma once
// Pieces shared by the suite definitions (catalogue_quick.cpp: quick; catalogue_paper.cpp:
// paper, rain-down study; studies.cpp: trade, extremes): scene building, override sets, the
// record format (records.cpp) and the case lists.
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "fluidbed/verification/suites.hpp"

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace fluidbed::verification::detail {

/// A number as the shortest text that reads back to it (theory::format_number).
std::string str(double x);
/// The plain settling at the run's contacts (the water-glass scene's own is soft settling).
extern const std::vector<std::string> plain_settling;
/// Quick water contacts: E = 1e7 Pa, dt = 5e-6 s (see catalogue_quick.cpp).
extern const std::vector<std::string> soft_water;
/// Short fall, slow start of the packing.
extern const std::vector<std::string> short_fall;
std::vector<std::string> cat(std::initializer_list<std::vector<std::string>> parts);

/// One record of results.json (suites/README.md: Output).
nlohmann::json make_record(const CaseSpec& spec, const std::string& scenario,
                           const std::string& quantity, const std::string& unit, const Score& s,
                           std::optional<double> paper, const std::string& reason, double wall_s,
                           nlohmann::json details = nlohmann::json::object());

/// The case's scene: shipped scene, overrides, closure, duration and inlet schedule.
scene::Scene build_scene(const CaseSpec& spec, const std::string& closure);
/// The inlet the registry gives the case's scenario (Scenario::inlet, scenarios.cpp).
void scenario_inlet(const CaseSpec& spec, scene::Scene& s);

/// Cases that run the same past (CaseSpec::shares_past_with): `donor` leaves it, the others
/// start from it; the rain-downs of one fit (names `prefix` + U_over_umf) share their packing.
void share_past(CaseSpec& c, const std::string& donor);
void share_plug_packing(CaseSpec& c, const std::string& prefix);

/// The quick suite's glass column (10 s, step 1.2 -> 1.5 mm/s at 5 s), 2D alumina bed at U
/// (0.25 s) and the walled 2D rain-down plug (30 d wide) dropped to U_over_umf x u_mf of the
/// plug; unnamed, no expectations.
CaseSpec glass_column_case();
CaseSpec alumina_2d_case(double U);
CaseSpec rain_down_case(double U_over_umf);
/// The quick suite's fluidization curves (glass in water, alumina in air; catalogue_quick.cpp).
CaseSpec glass_curve_case();
CaseSpec alumina_curve_case();

/// Kind::extreme: runs the case in this process and classifies its outcome (studies.cpp).
nlohmann::json run_extreme_case(const CaseSpec& spec, const std::string& dir,
                                const std::string& closure);

/// The suites' cases (suite_cases): quick (catalogue_quick.cpp), paper and rain-down-study
/// (catalogue_paper.cpp), trade and extremes (studies.cpp).
std::vector<CaseSpec> quick_cases();
std::vector<CaseSpec> paper_cases();
std::vector<CaseSpec> rain_down_study_cases();
std::vector<CaseSpec> trade_cases();
std::vector<CaseSpec> extreme_cases();

}  // namespace fluidbed::verification::detail
