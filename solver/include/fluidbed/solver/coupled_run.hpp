#pragma once
// The coupled DEM-CFD run: a scene (scene.hpp) becomes a packed bed of particles (dem/), a
// volume-averaged fluid (cfd/) and the exchange between them (coupling/), advanced together.
//
// One coupling interval (N DEM steps, dt_cfd = N dt_dem), from t^n:
//   1. voidage eps^n from the particle positions (coupling/voidage.hpp);
//   2. drag coefficients from u^n and v^n (coupling/exchange.hpp);
//   3. one fluid step with d(eps)/dt = (eps^n - eps^{n-1})/dt_cfd and the drag implicit, which
//      gives u^{n+1} and p^{n+1};
//   4. particle forces from u^{n+1}, p^{n+1}: drag and -grad(p) V_p, Eq. (1), exactly minus the
//      fluid's drag source;
//   5. N DEM steps with those forces held.
// The default N is coupling.relaxation_fraction times the particle relaxation time at the
// packed voidage. An interval beyond coupling.max_relaxation_fraction of it is refused.
//
// Every check runs before any step: the material (rho_p > rho_f), the DEM parameters and time
// step (dem/stability.hpp), the grid, the inlet schedule, the coupling interval. A run that goes
// unstable stops with a message naming the quantity, the step and the place.
#include "fluidbed/solver/cfd/fluid.hpp"
#include "fluidbed/solver/coupling/exchange.hpp"
#include "fluidbed/solver/coupling/inlet.hpp"
#include "fluidbed/solver/coupling/voidage.hpp"
#include "fluidbed/solver/dem/packing.hpp"
#include "fluidbed/solver/dem/stability.hpp"
#include "fluidbed/solver/dem/system.hpp"
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/material.hpp"

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fluidbed {

/// One row of the time series (timeseries.csv). SI units.
struct Sample {
  double t = 0;               ///< simulated time since the start of the run [s]
  double U_in = 0;            ///< superficial inlet velocity [m/s]
  double bed_height = 0;      ///< surface height from the voidage profile [m] (see bed_height())
  double eps_bed = 0;         ///< 1 - V_solid / (W D H): mean voidage below the surface [-]
  double eps_std = 0;         ///< standard deviation of the cell voidage below the surface [-]
  /// Inlet face minus outlet face (p = 0), hydrostatic rho_f g (box height) removed: the drop
  /// across the whole bed, its bottom half cell included (FluidSolver::inlet_pressure) [Pa]
  double pressure_drop = 0;
  double bed_weight_per_area = 0;  ///< N (rho_p - rho_f) g V_p / (W D) [Pa]
  /// Mean top (y + R) of the highest round(W / d) particles: a second surface measure [m]
  double top_particles_height = 0;
  double kinetic_energy = 0;  ///< particles, translational + rotational [J]
  double mass_balance = 0;    ///< fluid-mass residual of the last fluid step, relative [-]
  double momentum_balance = 0;  ///< |drag on particles - drag lost by fluid| / |drag| [-]
  double drag_on_particles_y = 0;  ///< [N]
  double max_Re = 0;          ///< [-]
  int cg_iterations = 0;
  double cg_residual = 0;
  /// dt_cfd / the least coupling limit of the last fluid step (coupling_stability.hpp): the
  /// bed's collective mode grows beyond 1 [-]
  double coupling_number = 0;
};

struct RunSummary {
  std::string scene;
  std::int64_t dem_steps = 0;
  std::int64_t fluid_steps = 0;
  int coupling_interval = 0;        ///< at the start (automatic: at most its ceiling)
  int coupling_interval_min = 0;    ///< smallest interval used (automatic intervals adapt)
  int coupling_interval_max = 0;    ///< largest interval used
  std::int64_t coupling_interval_changes = 0;  ///< how often the automatic interval changed
  double dt_dem = 0, dt_cfd = 0;
  double relaxation_time = 0;     ///< particle relaxation time at the packed voidage [s]
  double max_cfl = 0;
  double max_explicit_stability = 0;  ///< max FluidStepReport::explicit_stability (stops > 1)
  double max_mass_balance = 0;
  double max_momentum_balance = 0;
  double wall_seconds = 0;
  double fluid_seconds = 0;       ///< of which in the fluid solve and the exchange
  double ns_per_particle_step = 0;
  int limited_cells_max = 0;      ///< cells whose voidage hit the floor or ceiling
  /// Smallest particle relaxation time m/K met in the run [s] (the run stops if dt_cfd > 2x it).
  double min_relaxation_time = std::numeric_limits<double>::infinity();
  /// Least coupling limit min_i a*(eps_i) m_i / K'_i met in the run (coupling_stability.hpp) [s]
  double min_coupling_limit = std::numeric_limits<double>::infinity();
  double max_coupling_number = 0;   ///< max of dt_cfd / that limit over the fluid steps [-]
  double min_particle_voidage = 1;  ///< least voidage eps_i at a particle [-]
  double max_particle_Re = 0;       ///< largest particle Reynolds number [-]
};

/// One column of timeseries.csv: its name, SI unit, meaning and the Sample field it holds.
struct SampleColumn {
  const char* name;
  const char* unit;
  const char* meaning;
  double (*get)(const Sample&);
};
/// The columns of timeseries.csv, in file order (the one time-series format: `fluidbed run`
/// and `fluidbed verify` cases both write it).
const std::vector<SampleColumn>& sample_columns();
/// The column table as Markdown (docs/output.md is generated from it).
std::string sample_columns_markdown();
/// The run-folder reference (docs/output.md): the files, the columns, the VTK fields.
std::string output_reference_markdown();
void write_timeseries_header(std::ostream& out);
void write_timeseries_row(std::ostream& out, const Sample& s);

/// The name of a packed bed in a packing cache (`fluidbed run --pack-cache DIR`): a 64-bit
/// FNV-1a hash, in hex, of the keys that define the packing (as packed.json records them) and
/// of the commit that packs, so a cached bed is only reused by the code that packed it.
std::string packed_bed_key(const scene::Scene& scene);

/// A scene's entry in a packing cache folder: `from` is the entry when it holds a packed bed
/// (give it to CoupledRun as packed_from); otherwise empty, and `store` is where
/// store_packed_bed puts the bed that this run packs.
struct PackCacheEntry {
  std::string from, store;
};
PackCacheEntry pack_cache_entry(const std::string& cache_dir, const scene::Scene& scene);

class CoupledRun {
 public:
  /// Validates the scene and builds everything; packs the bed (deterministic for the seed).
  /// With `packed_from` (a run folder), the packed bed is loaded from its packed.ckpt instead
  /// of packed again; every key that defines the packing (material, particles but frozen,
  /// packing, box, dem but allow_unstable_dt, fluid.enabled) must equal the one recorded in its
  /// packed.json, or the run is refused naming the key. The run is then bitwise the one that
  /// packed.
  explicit CoupledRun(const scene::Scene& scene, bool verbose = true,
                      const std::string& packed_from = "");

  /// Advances `duration` seconds. With an output folder, writes timeseries.csv, summary.json,
  /// scene.toml and VTK snapshots there, and prints progress lines; a run that starts at t = 0
  /// writes its packed bed there as well (packed.ckpt, packed.json: `run --from`).
  void run(double duration, const std::string& out_dir = "");

  /// Advances to run time t_end (absolute, as time()); otherwise as run(). A run loaded from
  /// a checkpoint (load_checkpoint) continues its output in out_dir: the time series is cut
  /// back to the checkpoint's rows and appended, the snapshots and .pvd series go on.
  void run_until(double t_end, const std::string& out_dir = "");

  /// The run's whole state, in DIR/checkpoint/ (written to a temporary folder and renamed, so
  /// a run killed while writing keeps the previous one): dem.ckpt (particles, contacts, the
  /// neighbour list, dem/system.hpp) and run.ckpt (fluid fields, voidage and its previous
  /// value, the coupling interval and its automatic state, the inlet schedule, the clock, the
  /// output clock and the summary's counters, and the scene that ran). run() writes one at its
  /// end and every run.checkpoint_interval wall-clock seconds.
  void save_checkpoint(const std::string& dir) const;
  /// Writes the packed bed (packed.ckpt, packed.json) to dir, for `run --from` and resumes;
  /// only before the first step. run() does it when it starts at t = 0 with an output folder.
  void save_packed_bed(const std::string& dir) const;
  /// Stores the packed bed into a packing cache entry (pack_cache_entry's `store`): written to
  /// a temporary folder beside it and renamed into place, so a reader never sees half a bed;
  /// where another run stored the same bed first, that one is kept. Returns whether this run
  /// stored it. Only before the first step.
  bool store_packed_bed(const std::string& entry) const;
  /// Loads DIR/checkpoint/ into a run built from the same scene (every key but run.* must
  /// equal the checkpoint's, or it is refused naming the key); run_until() then continues
  /// bitwise as the uninterrupted run would have.
  void load_checkpoint(const std::string& dir);
  /// Starts this run from another run's checkpoint in DIR/checkpoint/ that shares its past: a
  /// run whose inlet schedule differs from this one's only after the checkpoint's time (the
  /// two steps of Fig. 2 from one steady bed). Every key but run.* and inlet.* must equal the
  /// checkpoint's, the two schedules must give the same velocity at every time up to the
  /// checkpoint's, and the automatic interval's ceiling (set from the schedule's top velocity)
  /// must be the same; otherwise it is refused (std::invalid_argument, naming what differs)
  /// before anything is loaded. This run keeps its own schedule; run_until() then continues
  /// bitwise as this run from its start would have. Give it a run built on the same packed bed
  /// (packed_from) whose inlet is already set.
  void load_shared_past(const std::string& dir);

  /// Runs until t (absolute run time) without output (used by verification cases).
  void advance_to(double t);
  /// Replaces the inlet schedule (times relative to now) and resets the fluid to the uniform
  /// flow of the new inlet velocity with hydrostatic pressure; the particles stay as they are.
  void reset_inlet(const coupling::InletSchedule& inlet);
  /// Replaces the inlet schedule from now on, its times in run time (as time()); the fluid and
  /// the clock carry on (a rain-down drops the velocity chosen from the packed plug). A fixed
  /// coupling.interval beyond the fluid's explicit limit at the new top velocity is refused.
  void set_inlet(const coupling::InletSchedule& inlet);

  const scene::Scene& scene() const { return scene_; }
  const theory::Material& material() const { return material_; }
  dem::DemSystem& dem() { return *dem_; }
  const dem::DemSystem& dem() const { return *dem_; }
  const cfd::FluidSolver* fluid() const { return fluid_.get(); }
  const dem::PackingResult& packing() const { return packing_; }
  const dem::StabilityReport& stability() const { return stability_; }
  const std::vector<double>& voidage() const { return eps_; }
  const std::vector<Sample>& samples() const { return samples_; }
  const RunSummary& summary() const { return summary_; }
  double time() const { return t_; }
  int coupling_interval() const { return interval_; }
  /// The least coupling stability limit min_i a*(eps_i) m_i / K'_i of the last fluid step (at
  /// the start: of the packed bed in the initial flow, with the automatic interval) [s];
  /// infinite before it is first evaluated (coupling_stability.hpp).
  double coupling_limit() const { return last_min_coupling_limit_; }
  /// The automatic interval's ceiling (from the particle relaxation time and the fluid's
  /// explicit limit at the schedule's top velocity); the fixed interval otherwise.
  int nominal_interval() const { return adaptive_interval_ ? nominal_interval_ : interval_; }
  double dt_cfd() const { return interval_ * dem_->config().dt; }
  std::string description() const;

  /// Surface height [m] from the row solid fraction phi_j on rows d/4 high, computed from the
  /// particles (exact sphere-slab volumes; not the fluid grid, to which a surface measure locks):
  /// H is where phi first reaches phi_ref / 2, scanning down from the top (linear between row
  /// centres). phi_ref is the packed bed's solid fraction, the mean over the lower half of its
  /// occupied rows, measured once after packing and then held. A reference that follows the
  /// expanding bed would move the threshold inside the diffuse surface layer and bias the rise
  /// rate.
  double bed_height() const;
  Sample sample() const;

 private:
  void interval_step();
  /// The limits known from the scene alone (lattice capacity, memory, time, the fluid's and
  /// the drag's explicit limits at one DEM step), before any allocation or packing.
  void preflight(const dem::DemConfig& cfg) const;
  void check_contacts_in_run() const;
  /// Automatic interval: the next interval from the last fluid step's explicit-stable dt and
  /// least coupling limit (coupling_stability.hpp), at most nominal_interval_
  /// (coupling_interval.cpp).
  void adapt_interval(double explicit_stable_dt, double min_coupling_limit);
  /// After each fluid step: the summary's coupling fields, the notes a run gives once (a closure
  /// beyond its validity, no interval within the coupling limit), the drag's stop.
  void check_coupling(const coupling::ExchangeLedger& ledger);
  /// What would make the coupling stable where no interval at this dem.dt can (a message part).
  std::string coupling_remedy(double limit_dt) const;
  /// load_checkpoint and load_shared_past: the checks, then the state.
  void load_state(const std::string& dir, bool shared_past);
  void refresh_cell_fields();
  void write_vtk(const std::string& dir, int index) const;

  scene::Scene scene_;
  bool verbose_;
  std::string packed_from_;  ///< run folder the packed bed was loaded from (empty: packed here)
  theory::Material material_;
  std::unique_ptr<dem::DemSystem> dem_;
  dem::PackingResult packing_;
  dem::StabilityReport stability_;
  coupling::CellGrid cells_;
  std::unique_ptr<coupling::CellWeights> weights_;
  std::unique_ptr<cfd::FluidSolver> fluid_;
  std::unique_ptr<coupling::Exchange> exchange_;
  std::optional<coupling::InletSchedule> inlet_;
  coupling::ExchangeSources sources_;
  std::vector<double> eps_, eps_old_, ux_, uy_, dpdx_, dpdy_;
  double eps_floor_ = 0, eps_ceiling_ = 1;  ///< fluid.eps_floor/ceiling, read once
  bool frozen_ = false;                     ///< particles.frozen, read once
  bool monitor_contacts_ = false;           ///< dem.allow_unstable_dt: check_contacts_in_run()
  int interval_ = 1;
  bool adaptive_interval_ = false;  ///< coupling.interval = 0: the interval follows the run
  int nominal_interval_ = 1;        ///< the automatic interval at the start, its upper bound
  double fluid_steps_dt_ = 0;       ///< length of the last DEM interval (0: none yet) [s]
  double t_ = 0;
  cfd::FluidStepReport last_fluid_{};
  double last_momentum_balance_ = 0;
  double last_drag_y_ = 0;
  double last_max_Re_ = 0;
  /// Smallest m/K of the last fluid step (the drag the DEM interval under way holds) [s].
  double last_min_relaxation_time_ = std::numeric_limits<double>::infinity();
  /// Least coupling limit of the last fluid step [s] (checkpointed: the sample reads it).
  double last_min_coupling_limit_ = std::numeric_limits<double>::infinity();
  bool closure_noted_ = false;   ///< the closure's validity note is given
  bool coupling_noted_ = false;  ///< the note that no interval is within the limit is given
  std::vector<Sample> samples_;
  double surface_phi_ref_ = 0;        ///< held reference of bed_height() (0: not yet set)
  mutable double last_phi_ref_ = 0;   ///< the reference bed_height() last used
  RunSummary summary_;
  /// Where the output of run() stands, so that a resumed run continues it.
  struct OutputClock {
    bool active = false;       ///< run() has started output in dir
    std::string dir;
    double next_out = 0, next_snap = 0;  ///< run times of the next sample and snapshot [s]
    std::int32_t snapshot = 0;           ///< index of the next snapshot file
    std::int64_t csv_rows = 0;           ///< rows of timeseries.csv written (header excluded)
    std::vector<double> snapshot_times;  ///< times of snapshots 0 .. snapshot-1 [s]
  };
  OutputClock clock_;
  void write_series(const std::string& dir, bool with_final) const;  ///< the .pvd files
  double final_snapshot_time_ = -1;  ///< time of the end-of-run snapshot (index clock_.snapshot)
};

}  // namespace fluidbed
