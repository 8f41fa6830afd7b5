#pragma once
// Initial packing (as in the paper, Sect. 3): particles on a regular lattice filling the box,
// random velocities from a seeded RNG, settling under gravity until the mean kinetic energy per
// particle falls below ke_ratio * m g d (the energy to lift one particle by one diameter).
// Faster settling, opt-in (settle): the lattice falls with softer contacts (settle_stiffness)
// at the larger dt they allow; after the fall a global viscous damping (damping_time) quenches
// the bouncing; the bed is stiffened to the run's moduli, damped, at the run's dt; and it must
// then be at rest undamped at the run's moduli. The defaults (1 and 0) are the plain settling
// of the run's own contacts. The springs keep their tangential forces through each stiffening.
// The shipped water-glass scene uses it (settle_stiffness 0.01, damping_time 5 ms; the fall's dt
// is capped at the run's dt * settle_stiffness^(-2/5), as the contact time scales): its
// 15000-particle bed packed in 47 s on one thread (plain: 340 s), eps0 0.4349 against the plain
// settling's 0.4317. The verification suites' reduced beds keep the plain settling. Not the
// default. At settle_stiffness 0.1 the paper's water bed packed in 63 s, eps0 0.4366; with the
// dt cap, the 300-particle beds of the soft-settling test came out 0.0077 denser than plain at
// 0.1 (mean of seeds 1-3; 0.0019 at 0.01, the tolerance is 0.005). Over seeds 1-3 the
// steady voidage errors of three quick-suite records were, soft against plain (percent):
// glass-2d-4.0 -1.74 -1.82 -1.41 against -1.49 -1.20 -1.82, alumina-2d-5.0 -1.86 -1.53
// -2.42 against -1.73 -1.62 -1.97, glass-column -0.69 -0.78 -0.65 against -0.66 -0.68 -0.75:
// no difference beyond the seeds' scatter. But with it as the default
// the column test's rise from the packed bed came out -6.2 % (tolerance 5 %; plain, seeds 1
// and 2: +1.7 %, -8.6 %), and alumina-2d-5.0 at seed 3 fails (tolerance 2 %). Those records
// sit inside their own realisation scatter; their bands come first (issue 13).
#include <functional>
#include <string>
#include <cstdint>

namespace fluidbed::dem {

class DemSystem;
struct DemConfig;

struct PackingOptions {
  int n_particles = 0;
  double radius = 0;             ///< [m]
  int species = 0;
  std::uint64_t seed = 1;        ///< RNG seed (std::mt19937_64)
  double random_speed = 0.05;    ///< velocity components uniform in +-random_speed [m/s]
  double lattice_fill = 0.98;    ///< fraction of the box height the lattice may use [-]
  double ke_ratio = 1e-4;        ///< settled when mean KE < ke_ratio * m g d [-]
  double check_interval = 2e-3;  ///< [s] of simulated time between KE checks
  double max_time = 5.0;         ///< [s] simulated settling time before giving up
  double min_time = 0.0;         ///< [s] do not stop before (0: free-fall time of the box)
  /// Settling time step [s]; 0: min(config dt, t_c(v_fall) / steps_per_contact) with t_c the
  /// Hertz particle-particle contact time at the free-fall speed from the lattice top. The
  /// system's dt is restored afterwards (falling particles hit much faster than the settled bed
  /// ever moves, so the paper's dt cannot resolve these impacts: see stability.hpp).
  double dt_settle = 0.0;
  double steps_per_contact = 10.0;  ///< [-] for the automatic dt_settle
  /// Young's moduli while the lattice falls, relative to the run's [-] (1: the run's own). The
  /// contact time grows as E^(-2/5), and dt_settle with it; the bed is then stiffened to the
  /// run's moduli in steps of stiffen_factor, damped, at the run's dt, and must come to rest
  /// once more undamped at the run's moduli before it counts as settled.
  double settle_stiffness = 1.0;
  double stiffen_factor = 3.16227766016838;  ///< [-] sqrt(10): two steps per decade
  /// Time constant of the global viscous damping (v <- v exp(-dt/tau) each step) applied once
  /// the lattice top has landed (after min_time) and while stiffening [s]; 0: none (the bed
  /// comes to rest by its contacts' damping alone).
  double damping_time = 0.0;
  /// Called at a KE check once at least progress_interval wall seconds have passed since the
  /// last call (empty: silent): settling time so far [s], mean KE per particle over the
  /// threshold [-], the time step of the phase [s], the phase ("fall", "damped", "stiffen",
  /// "at rest").
  std::function<void(double t, double ke_over_threshold, double dt, const char* phase)> progress;
  double progress_interval = 5.0;  ///< [s] wall clock
};

/// Places n_particles on a rectangular lattice (spacing >= 2R + gap) from the bottom up, with
/// random velocities; planar mode z = 0, full3d z = 0 with a random z velocity as well.
/// Throws std::invalid_argument if they do not fit.
void place_lattice(DemSystem& system, const PackingOptions& options);
/// How many particles of this radius the initial lattice holds in the box of `config` (its
/// spacing is 1.05 d, over lattice_fill of the height); place_lattice refuses more.
long long lattice_capacity(const DemConfig& config, double radius, double lattice_fill);

struct PackingResult {
  double settle_time = 0;        ///< [s]
  std::int64_t steps = 0;
  double ke_per_particle = 0;    ///< [J] at the end
  double ke_threshold = 0;       ///< [J]
  double dt_settle = 0;          ///< [s] time step used for settling
  bool converged = false;
  double surface_height = 0;     ///< [m]
  double eps0 = 0;               ///< [-]
};

/// One line of every option that shapes the packed bed (not the progress callback), exact to
/// the last bit: two packings with equal lines give bitwise equal beds on the same code.
std::string describe(const PackingOptions& options);

/// Automatic settling time step (see PackingOptions::dt_settle) for the current particles.
double settling_time_step(const DemSystem& system, const PackingOptions& options);

/// Runs until settled (or max_time) with dt_settle, restores dt, zeroes velocities, reports
/// the voidage.
PackingResult settle(DemSystem& system, const PackingOptions& options);

struct VoidageResult {
  double surface_height = 0;  ///< [m]
  double solid_volume = 0;    ///< [m^3] below the surface
  double eps = 0;             ///< [-]
};
VoidageResult bed_voidage(const DemSystem& system);

/// place_lattice + settle.
PackingResult pack_bed(DemSystem& system, const PackingOptions& options);

}  // namespace fluidbed::dem
