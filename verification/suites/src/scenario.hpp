#pragma once
// What the scenarios, the drive and the records share: a run as driven (Row, PlugRow, Driven),
// what a scenario adds to the drive (DriveHooks) and needs for its analysis (Analysis), the
// scenario registry (Scenario, scenarios(): scenarios.cpp), the drive (driver.cpp) and each
// scenario's own functions (scenario_column.cpp, scenario_regime.cpp, scenario_rain_down.cpp,
// scenario_curve.cpp; the extremes' runner: studies.cpp).
#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/material.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "fluidbed/verification/suites.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace fluidbed::verification::detail {

struct Row {
  double t, U_in, H, eps_bed, eps_std, dp;
  double H_top = 0;  ///< mean top (y + R) of the highest W/d particles: a second surface measure
};

/// Drives one run: samples every `interval`, voidage fields from `fields_from`, checkpoints,
/// progress, and resume from dir/checkpoint.* (see README: what resumes).
/// Rain-down: the plug held against the top grid at one sample (plug_members, plug_state),
/// written to plug.csv (t, members, volume, phi_interior, thickness; SI).
struct PlugRow {
  double t = 0;
  int members = 0;
  double volume = 0, phi_interior = 0, thickness = 0;
};

struct Driven {
  std::vector<Row> rows;
  std::vector<VoidageField> fields;
  std::vector<PlugRow> plug;
  /// The inlet velocity the event (DriveHooks) chose at its time; NaN without one [m/s].
  double inlet_after_event = std::numeric_limits<double>::quiet_NaN();
  double eps0 = 0;
  int n_particles = 0;
  double wall_s = 0;
  nlohmann::json run_info;
  /// The case as run: its schedule timed to the bed (timed_to_bed), which the analysis reads.
  CaseSpec spec;
  /// A rescore of a folder without fields.csv (the paper campaign's gold keeps no fields): the
  /// records stored in its case.json, whose field-based verdicts are then carried over.
  std::optional<nlohmann::json> stored_records;
};

/// What a scenario adds to the generic drive: a one-time event that chooses the inlet velocity
/// from the run's state, a plug measure at every sample, and an early end.
struct DriveHooks {
  double event_time = -1;  ///< < 0: no event
  std::function<double(const CoupledRun&, const Driven&)> event;  ///< the inlet from then on [m/s]
  bool track_plug = false;  ///< measure the plug against the top grid at every sample
  std::function<bool(const Driven&)> done;  ///< true: the run has what it needs, it stops
  /// The inlet schedule from the packed bed's voidage eps_ref (the first sample's eps_bed),
  /// set before the first step (a fluidization curve's levels); empty: the scene's.
  /// The case is the one timed to the bed (timed_to_bed).
  std::function<coupling::InletSchedule(const CaseSpec&, double eps_ref)> inlet_from_bed;
};

/// What one scenario needs from the rest of the harness: its analysis's inputs.
struct Analysis {
  const CaseSpec& spec;
  const Driven& d;
  const std::string& closure;
  const theory::Material& m;
  const scene::Scene& s;
  const theory::ParticleBed& bed;  ///< the PBM at the run's packed voidage
  const std::string& extra_reason;
  nlohmann::json& extra;            ///< case.json "extra" (a rain-down's chosen velocity)
};

/// A scenario: its name in the records, the inlet its scene starts with, how it is sampled,
/// the hooks of its drive and its analysis, or a runner of its own (the extremes). Adding a
/// scenario is one Kind, one row of scenarios() and its functions.
struct Scenario {
  Kind kind;
  const char* name;
  void (*inlet)(const CaseSpec&, scene::Scene&);
  bool sample_at_interval;  ///< sample every spec.sample_interval (else snapshot_interval)
  bool keep_fields;         ///< voidage fields from spec.snapshot_from (the regime's bubbles)
  DriveHooks (*hooks)(const CaseSpec&, const std::string& closure, const theory::Material&);
  nlohmann::json (*analyse)(const Analysis&);
  nlohmann::json (*run)(const CaseSpec&, const std::string& dir, const CaseOptions&);  ///< null: drive()
  /// The schedule timed to the packed bed (timed_to_bed); null: the spec's times as written.
  CaseSpec (*timed)(const CaseSpec&, const theory::ParticleBed&, double H0, double eps_start);
};

/// The scenario registry, one row per Kind (scenarios.cpp).
const std::vector<Scenario>& scenarios();
/// The row of a kind; std::logic_error where none is registered.
const Scenario& scenario(Kind kind);

/// `t` moved later to `t_min` in whole sampling intervals (scenarios.cpp).
double later_by_intervals(double t, double t_min, double interval);

/// The schedule of a case as json (case.json "schedule", case_state.json; driver.cpp).
nlohmann::json schedule_json(const CaseSpec& c);

/// Drives one run of a case of scenario `sc` (driver.cpp; see PlugRow): sampled as the scenario
/// says, with its hooks.
Driven drive(const Scenario& sc, const CaseSpec& spec_in, const std::string& dir,
             const CaseOptions& o, const DriveHooks& hooks = {});

template <class F>
std::vector<double> column(const std::vector<Row>& rows, F f) {
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(f(r));
  return v;
}

// The inlet schedule each scenario's scene starts with (Scenario::inlet).
void inlet_step(const CaseSpec& spec, scene::Scene& s);          // scenario_column.cpp
void inlet_fixed(const CaseSpec& spec, scene::Scene& s);         // scenario_regime.cpp
void inlet_packing_plug(const CaseSpec& spec, scene::Scene& s);  // scenario_rain_down.cpp
void inlet_closed(const CaseSpec& spec, scene::Scene& s);        // scenario_curve.cpp

/// The steady voidage's tolerance reason (scenario_column.cpp), shared with the regime's.
extern const char* voidage_reason;

// Each scenario's analysis (Scenario::analyse), drive hooks (Scenario::hooks) and schedule
// timed to the bed (Scenario::timed), in its scenario_<name>.cpp.
nlohmann::json analyse_column(const CaseSpec& spec, const Driven& d, const theory::ParticleBed& bed,
                              const std::string& extra_reason);
nlohmann::json analyse_regime(const CaseSpec& spec, const Driven& d, const theory::ParticleBed& bed,
                              const std::string& extra_reason);
nlohmann::json analyse_curve(const CaseSpec& spec, const Driven& d, const std::string& closure,
                             const theory::Material& m, const scene::Scene& s,
                             const std::string& extra_reason);
nlohmann::json analyse_rain_down(const CaseSpec& spec, const Driven& d, const std::string& closure,
                                 const theory::Material& m, const scene::Scene& s,
                                 nlohmann::json& extra);
DriveHooks rain_down_hooks(const CaseSpec& spec, const std::string& closure,
                           const theory::Material& m);
DriveHooks curve_hooks(const CaseSpec& spec, const std::string& closure, const theory::Material& m);
CaseSpec timed_column(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                      double eps_start);
CaseSpec timed_regime(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                      double eps_start);
CaseSpec timed_curve(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                     double eps_start);

// Rain-down band per velocity: the speed is not predicted at U > u_mf (only its limit u_D as
// U -> u_mf is theory, Eq. 8), but it must be a dynamic-shock speed of the order of u_D and
// fall as U rises; (0.25, 1.2) u_D brackets the paper's Fig. 5 points (about 0.6-1.1 u_D).
constexpr double rain_down_band_lo = 0.25, rain_down_band_hi = 1.2;

}  // namespace fluidbed::verification::detail
