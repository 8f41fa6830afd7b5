#pragma once
// The verification suites: each case is one coupled DEM-CFD run (CoupledRun) of a shipped scene
// with overrides, and the records it yields, each scored against the PBM built on the closure
// the run uses (scoring.hpp). Case definitions and what each checks: catalogue_quick.cpp,
// catalogue_paper.cpp, studies.cpp and README.md.
#include <nlohmann/json.hpp>

#include <exception>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fluidbed::theory {
class ParticleBed;
}

namespace fluidbed::verification {

/// The scenario of a case. Each has one row in the scenario registry (scenarios.cpp,
/// scenarios()): its record name, its scene's inlet, its sampling, its drive hooks and its
/// analysis (or a runner of its own). A new scenario is one value here, one row there and its
/// functions; nothing else switches on the kind.
enum class Kind {
  column,     ///< 1D column: step from packed (Eq. 7), steady voidage, step from steady, final
  regime,     ///< 2D bed at one velocity: steady voidage and spread, bubbles tracked
  rain_down,  ///< plug against the top grid, velocity dropped: detachment-interface speed
  extreme,    ///< a run at an edge of the parameter space: refused, stopped, or checked
  fluidization_curve,  ///< staircase ramp of the inlet up and down: dp(U), plateau, u_mf
};

/// The record `scenario` of a case kind: step-change, regime, rain-down, extremes,
/// fluidization-curve.
const char* scenario_name(Kind kind);

/// One run of the speed-accuracy trade study (suite "trade"): which cost knob it turns from
/// its group's base settings. Each knob is swept alone; its finest setting is the reference.
struct TradeInfo {
  std::string group;                 ///< base case, e.g. "water-step"
  std::string knob = "base";         ///< "base", or dt, E, coupling_interval, grid, ...
  std::string value;                 ///< the knob's setting as shown to users
  std::optional<double> value_num;   ///< the same as a number, where it is one
  /// Record quantities scored, each with the trade id it is reported under.
  std::vector<std::pair<std::string, std::string>> quantities;
  std::vector<std::string> finest_for;  ///< knobs whose sweep this run is the finest of
};

/// One run of the stability-at-the-extremes matrix (suite "extremes"). It ends in one of:
/// "refused" (std::invalid_argument before any step), "stopped" (an instability detected
/// during the run, with its message), "stable-accurate" (ran, sane, and the check holds) or
/// "unstable-undetected" (ran without a message but insane or wrong: always a bug).
struct ExtremeInfo {
  enum class Check {
    packed_at_rest,  ///< bed below u_mf: voidage stays at the packed eps0
    batch_settling,  ///< dilute suspension at U = 0: particle speed vs U_eq(voidage seen)
    steady_voidage,  ///< fluidized: mean voidage over the last 40 % vs eps_eq(U)
    packs_at_grid,   ///< U >> u_t: the bed sits as a plug against the top grid
  };
  std::string edge;                  ///< what is extreme, one line
  std::string expected_outcome;      ///< stable-accurate, refused or stopped
  Check check = Check::packed_at_rest;
  double tolerance = 0.02;           ///< relative, on the check
  double U_over_umf = 0;             ///< > 0: inlet = this x u_mf(eps0 measured) from t = 0
  std::string reason;                ///< why this check and tolerance
  /// refused or stopped: a fragment the message must contain (the key or quantity it names);
  /// a refusal or stop for another reason is not the expected outcome.
  std::string expected_message;
};

/// The outcome a record is expected to have; the quick suite's test checks it.
/// "pass"; "scatter": the record's realisations (runs that differ only in particles.seed,
/// verification/gold/quick-seeds.json) straddle its tolerance, so its verdict is a draw; it is
/// then expected to lie in `range` (the seeds' values widened by half their spread on each
/// side), pass or fail; or "fail": a bounded expected failure, its measured value expected in
/// `range` and its cause (tested by a named run or test) in `reason`. Off the range either is a
/// regression; an expected failure that passes is an improvement.
struct Expectation {
  std::string quantity;  ///< record quantity it applies to
  bool pass = true;      ///< false: an expected failure (always with a range)
  std::string reason;    ///< why a fail is expected (its tested cause), or why it scatters
  std::optional<std::pair<double, double>> range;  ///< [low, high] of measured
  std::string closure;   ///< the closure whose runs it applies to; empty: every closure
  // Where it came from (the expectations file's fields; the reason is composed from them):
  std::vector<double> realisations;  ///< the values the range was widened from; empty: range given
  std::string runs, where;           ///< scatter: which runs gave them, and the file holding them
  std::string why;                   ///< scatter: why it scatters; fail: its tested cause
};

/// [min - w/2, max + w/2], w = max - min: the range of a record's realisations (runs that
/// differ only in particles.seed, or other runs of the same state) widened by half their
/// spread on each side.
std::pair<double, double> widened_range(const std::vector<double>& realisations);

/// The scatter expectation of a record whose realisations straddle its tolerance: the range
/// widened_range(realisations), and a reason naming the runs (`runs`, e.g. "seeds 1 and 2 of
/// difelice", then `where`, the files that hold them) and their values, then `why`.
Expectation scatter_by_realisations(const std::string& quantity, const std::string& closure,
                                    const std::vector<double>& realisations,
                                    const std::string& runs, const std::string& where,
                                    const std::string& why);

/// The scatter expectation of a record measured at several seeds of `closure`'s runs: the
/// range [min - w/2, max + w/2], w = max - min, and a reason that lists the values.
Expectation scatter_limited(const std::string& quantity, std::initializer_list<double> seeds,
                            const std::string& why, const std::string& closure = "difelice");

/// A bounded expected failure of the record `quantity` on runs of `closure`: measured
/// expected in [low, high]; `cause` names the run or test that shows why.
Expectation bounded_failure(const std::string& quantity, const std::string& closure,
                            double low, double high, const std::string& cause);

/// bounded_failure with the range widened_range(realisations).
Expectation bounded_by_realisations(const std::string& quantity, const std::string& closure,
                                    const std::vector<double>& realisations,
                                    const std::string& cause);

struct CaseSpec {
  std::string name;
  Kind kind = Kind::column;
  std::string scene;               ///< shipped scene name
  std::vector<std::string> sets;   ///< key=value overrides
  std::string doc;                 ///< one line: what the case checks
  double duration = 1;             ///< simulated time [s]
  double sample_interval = 0.02;   ///< time-series sampling [s]
  // column
  double u1 = 0, u2 = 0;           ///< inlet velocities [m/s]; u2 = 0: no second step
  double t_step = 0;               ///< time of the step u1 -> u2 [s]
  double steady_window = 1;        ///< length of the steady windows (before t_step, at the end) [s]
  double slope_fraction = 0.4;     ///< Eq. (7) fit from packed until this fraction of the predicted change
  double steady_slope_fraction = 0.4;  ///< the same for the step from the steady state
  /// Score the rise from the packed bed and the steady voidage at u1 (false: a second step of
  /// a column whose first 5 s another case already scores)
  bool score_from_packed = true;
  /// A column whose run before t_step is another case's of the suite (the same scene, seed,
  /// packed bed and inlet before the step; only u2 differs): where that case has left its state
  /// at its last sample before the step (OUT/cases/<shares_past_with>/past/, leaves_past),
  /// this case starts there instead of running that part again, bitwise the same run (the
  /// check is CoupledRun::load_shared_past); otherwise it runs from its start. Empty: none.
  std::string shares_past_with;
  /// Leaves the run's state at its last sample before t_step in DIR/past/ (with the packed
  /// bed and the time series up to there) for the cases that share it.
  bool leaves_past = false;
  double slope_tolerance = 0.05;
  double voidage_tolerance = 0.02;
  // regime
  double U = 0;                    ///< inlet velocity [m/s]
  double snapshot_from = 0;        ///< snapshots (and the steady window) from this time [s]
  double snapshot_interval = 2e-3; ///< [s]
  /// Column and regime: the windows start no earlier than `fill_margin` times the time the
  /// PBM of the run's closure gives the bed to fill its new state (fill_time, Eq. 7); the
  /// times above are the shortest, a closure that expands further gets longer ones
  /// (timed_to_bed). 0: the times as written.
  double fill_margin = 1.25;
  // rain-down
  double U_pack = 0;               ///< velocity packing the bed against the top grid [m/s]
  double t_drop = 0;               ///< time of the drop [s]
  /// Rain-down: the inlet after the drop is U_over_umf x u_mf(eps_plug), eps_plug measured on
  /// the packed plug's interior at t_drop (the velocity is chosen by the run, not fixed).
  double U_over_umf = 0;
  /// Rain-down: the cases of one fit of speed against U - u_mf (aggregate_records); the fit's
  /// records are named `<fit_group>-fit/...`; empty: in no fit.
  std::string fit_group = "rain-down";
  // fluidization curve: inlet levels as fractions of u_mf(eps of the packed bed), each held
  // `hold` seconds and read over its last `window_fraction`; the rising branch, then the
  // falling one. Levels <= packed_max u_mf make the packed line, >= fluidized_min the plateau.
  std::vector<double> curve_up, curve_down;
  double hold = 0;                   ///< each rising level [s]
  double hold_down = 0;              ///< each falling level (the bed re-packs first) [s]
  double window_fraction = 0.5;
  double packed_max = 0.8, fluidized_min = 1.15;
  double curve_slope_tolerance = 0.03, curve_plateau_tolerance = 0.01, curve_umf_tolerance = 0.03;
  double curve_settled_tolerance = 0.005;  ///< largest |drift| of a level, absolute
  std::string curve_reason;        ///< why these tolerances, for this bed
  std::vector<Expectation> expected;  ///< records not listed are expected to pass
  std::optional<TradeInfo> trade;      ///< suite "trade" only: records are informational
  std::optional<ExtremeInfo> extreme;  ///< Kind::extreme only
  /// The `case.<name>=<value>` sets applied by with_case_sets (case.json run "case_overrides").
  std::vector<std::string> case_sets;
};

/// A case parameter a user may override for one run, `--set case.<name>=<value>` (verify):
/// declared once, with its unit, allowed range [lo, hi] and doc; `applies` says which cases
/// have it (a case without it refuses the key).
struct CaseParameter {
  const char* name;
  const char* unit;
  double lo, hi;
  const char* doc;
  double CaseSpec::*member;
  bool (*applies)(const CaseSpec&);
  const char* applies_to;  ///< which cases have it, for the error message
};
const std::vector<CaseParameter>& case_parameters();

/// Whether a `--set` argument is a case parameter's (`case.` prefix) rather than a scene key's.
bool is_case_set(const std::string& arg);

/// The spec with its `case.<name>=<value>` entries of `sets` applied to the declared case
/// parameters and moved to `case_sets`. Throws std::invalid_argument naming the key, the value
/// and the allowed range (or the declared names) for an unknown key, a value out of range, a
/// key the case does not have, or a drop at or after the case's end.
CaseSpec with_case_sets(const CaseSpec& spec);

/// Names: "quick", "paper", "trade" (speed-accuracy study) and "extremes" (stability matrix).
std::vector<CaseSpec> suite_cases(const std::string& suite);

struct CaseOptions {
  std::string closure;   ///< empty: the scene's
  bool verbose = false;  ///< progress lines on stdout
  double checkpoint_every_s = 0;  ///< wall seconds between checkpoints (0: none)
  /// A packing cache folder (`fluidbed run --pack-cache`): a case whose packed bed is there
  /// loads it instead of packing (bitwise the same run), and one that packs stores its bed
  /// there for the cases after it. A suite run gives its cases OUT/pack-cache. Empty: none.
  std::string pack_cache;
  /// Re-score only: read timeseries.csv, fields.csv and the run info of an earlier case.json
  /// in the folder instead of running (scoring changes without new simulations).
  bool rescore = false;
  /// Tests of the resume: stop the case at this run time [s] as a kill would, after writing
  /// its checkpoint there, by throwing CaseInterrupted; < 0: run to the end.
  double stop_at = -1;
};

/// Thrown by run_case at CaseOptions::stop_at.
struct CaseInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs one case into `dir` (timeseries.csv, fields, case.json) and returns case.json's content:
/// {"case", "scenario", "run": {scene, commit, dt, coupling_interval, voidage_method, closure,
/// wall_s, ...}, "records": [...], "extra": {...}}. With checkpoints, resumes from dir/checkpoint.
nlohmann::json run_case(const CaseSpec& spec, const std::string& dir, const CaseOptions& options);

/// Change of a bed's height H0 from voidage eps_a to eps_b: H0 ((1 - eps_a)/(1 - eps_b) - 1),
/// the particle volume H (1 - eps) conserved [m].
double height_change(double H0, double eps_a, double eps_b);

/// Time for a bed of height H0 at voidage eps_a, carried at u_a, to fill its new state eps_b
/// after a step to u_b: the surface moves at u_b - u_a (Eq. 7) until the new state reaches it,
/// over height_change(H0, eps_a, eps_b) [s].
double fill_time(double H0, double eps_a, double eps_b, double u_a, double u_b);

/// The case's schedule timed to its bed: a column's step and end, a regime's snapshot window,
/// moved later where the PBM of the run's closure (bed, built on the measured eps0) needs
/// longer to fill the state a window scores: each window starts at least
/// spec.fill_margin x fill_time after the change of inlet it follows (the first from the
/// packed bed: H0, eps_start, u_mf). The windows keep their lengths; times are never shortened.
/// Other kinds, and fill_margin = 0, are returned unchanged.
CaseSpec timed_to_bed(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                      double eps_start);

/// Records computed across cases (the rain-down fit of speed vs excess velocity).
std::vector<nlohmann::json> aggregate_records(const std::vector<nlohmann::json>& cases);

/// How a run that threw ended: "refused" (std::invalid_argument: a limit or a value checked
/// before any step), "stopped" (fluidbed::Instability: an instability detected during the run)
/// or "error" (anything else: a bug, which no expectation accepts).
const char* failure_outcome(const std::exception& e);

/// The trade study's table (results.json "trade"): one entry per run and trade id, with the
/// error against the PBM and against the finest run of the knob's sweep. `failures`: cases that
/// did not run to the end, by name: {"outcome": failure_outcome(), "message": what()}.
nlohmann::json trade_table(const std::vector<CaseSpec>& specs,
                           const std::map<std::string, nlohmann::json>& case_jsons,
                           const std::map<std::string, nlohmann::json>& failures);

/// Applies the suite's expectations to a record list: sets "expected" and "expected_reason".
void apply_expectations(const CaseSpec& spec, nlohmann::json& records);
/// One expectation on one record, where it applies (its closure is the record's run's, or
/// empty): "expected", "expected_reason" and, for "scatter" and "fail", "expected_range".
/// Returns whether it applied; an expected fail without a range is a std::logic_error.
bool apply_expectation(const Expectation& e, nlohmann::json& record);
/// Whether a record's outcome contradicts its expectation: an expected pass that fails, or a
/// scatter-limited record or an expected failure whose measured value is outside its
/// expected_range (or not finite).
bool is_regression(const nlohmann::json& record);

}  // namespace fluidbed::verification
