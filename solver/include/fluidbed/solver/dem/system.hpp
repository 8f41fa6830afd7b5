#pragma once
// DemSystem: the DEM of spheres under gravity, with Hertz-Mindlin contacts (contact_model.hpp),
// plane walls and a porous top grid, planar (z locked, w_z only) or full 3D between walls.
//
// Integrator: velocity Verlet in the kick-drift-kick form of LAMMPS fix nve/sphere:
//   v^{n+1/2} = v^n + dt/2 a^n,  w^{n+1/2} = w^n + dt/2 alpha^n        (half kick)
//   x^{n+1}   = x^n + dt v^{n+1/2}                                     (drift)
//   [hook: external forces may be set from x^{n+1}, v^{n+1/2}]
//   a^{n+1}   = F(x^{n+1}, v^{n+1/2}, w^{n+1/2}) / m                   (forces; dashpots and
//               tangential history use the half-step velocities)
//   v^{n+1}   = v^{n+1/2} + dt/2 a^{n+1}                               (half kick)
// Second order for conservative forces, symplectic, time reversible.
//
// Forces (src/dem/force_sweep.hpp): a vectorised loop over the half neighbour list's slots
// evaluates each pair's contact law into the slot's own storage; a loop over particles sums,
// in slot order, the particle's own row and the slots where it is the partner j, adds walls,
// gravity and external force, and kicks. On several threads (OpenMP) each thread takes the
// slots of its particles' rows, then, after a barrier, its particles. No atomics, no
// reductions over floating-point sums: bitwise the same result for any thread count.
//
// Fluid coupling: write per-particle forces into particles().fx_ext/fy_ext/fz_ext (persistent),
// or install set_external_force_hook(), called once per step after the drift with the new
// positions and half-step velocities; read positions/velocities from particles().
#include "fluidbed/solver/instability.hpp"
#include "config.hpp"
#include "contact_model.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"
#include "walls.hpp"

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fluidbed::dem {

/// Thrown when a run goes unstable: names the quantity, the step and the particle and place.
class DemInstability : public Instability {
 public:
  using Instability::Instability;
};

/// Energies of the current state [J] (serial sums, diagnostic).
struct EnergyReport {
  double kinetic_translational = 0;
  double kinetic_rotational = 0;
  double potential_gravity = 0;  ///< m g y
  double elastic = 0;            ///< Hertz (8/15) E* sqrt(R*) delta^(5/2), pairs and walls
  double total() const {
    return kinetic_translational + kinetic_rotational + potential_gravity + elastic;
  }
};

class DemSystem {
 public:
  /// Validates `config` (throws std::invalid_argument naming key, value and range).
  explicit DemSystem(DemConfig config);

  /// Adds a sphere; returns its index. Throws std::invalid_argument on bad radius/species or a
  /// centre outside the box.
  std::size_t add_particle(double x, double y, double z, double radius, int species = 0,
                           double vx = 0, double vy = 0, double vz = 0);

  /// Advances one step dt (see the integrator above). On the first call the time step is checked
  /// against the stability limit (stability.hpp) unless config.allow_unstable_dt; throws
  /// std::invalid_argument naming dt, its value and the limit. Throws DemInstability on NaN/inf,
  /// |v| > max_speed or overlap > max_overlap_ratio * R.
  void step();
  void run(std::int64_t n_steps);

  /// Called once per step after the drift, before the contact forces (fluid coupling).
  void set_external_force_hook(std::function<void(DemSystem&)> hook) { hook_ = std::move(hook); }

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  const DemConfig& config() const { return config_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const PairList& pair_list() const { return nl_; }
  const ContactPairParams& pair_params(int species_i, int species_j) const {
    return pp_params_[static_cast<std::size_t>(species_i * n_species_ + species_j)];
  }
  const ContactPairParams& wall_params(int species_i) const {
    return pw_params_[static_cast<std::size_t>(species_i)];
  }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  std::size_t size() const { return p_.size(); }

  /// Sets a new time step (re-checked on the next step unless allow_unstable_dt).
  void set_dt(double dt);
  /// Scales every Young's modulus (particles and walls) by `scale` in (0, 1] (1: the config's
  /// own); the packing settles with softer contacts (packing.hpp). Re-checks dt on the next step.
  void set_stiffness_scale(double scale);
  double stiffness_scale() const { return stiffness_scale_; }
  /// Multiplies every velocity and angular velocity by `factor` (global viscous damping of the
  /// packing: factor = exp(-dt / tau) per step).
  void scale_velocities(double factor);
  /// Zeroes all velocities and angular velocities.
  void freeze();

  EnergyReport energy() const;
  /// Number of pairs and walls in contact (overlap > 0) and the deepest overlap/R [-].
  struct ContactStats {
    std::int64_t pair_contacts = 0, wall_contacts = 0;
    double max_overlap = 0;        ///< [m]
    double max_omega_dt = 0;       ///< sqrt(S_n/m*) dt of the stiffest current contact [-]
    bool max_omega_is_wall = false;
    /// Gershgorin bound on the bed's highest linearised frequency times dt:
    /// max_i sqrt(2 sum_j (S_n + k_t)_ij / m_i) dt (a particle in many stiff contacts vibrates
    /// faster than any single contact; this is the number the Verlet limit applies to) [-]
    double bed_omega_dt = 0;
  };
  ContactStats contact_stats() const;

  /// Full binary state (particles, forces, neighbour list with contact history, wall history,
  /// step, time) for bitwise restart. The config is not stored: restore into a system built
  /// from the same config (checked: mode and walls; the system keeps its own dt, and the
  /// resumed run is bitwise identical to an uninterrupted one when dt is the same).
  void save_checkpoint(const std::string& path) const;
  void load_checkpoint(const std::string& path);

  /// Forces a neighbour-list rebuild at the next step (after moving particles by hand).
  void invalidate_neighbors() { need_build_ = true; }

 private:
  template <Mode M>
  void step_impl();
  /// The force sweep (src/dem/force_sweep.hpp) and the second half kick.
  void forces_and_kick(bool first_evaluation);
  void build_neighbors();
  void build_contact_params();
  /// Incoming lists and per-slot contact constants of nl_ (after a build or a load).
  void derive_pair_data();
  /// the threaded planar sweep's ranges and halo for `threads` ranges (kept until they change)
  void find_halo(int threads);
  void check_time_step();
  [[noreturn]] void report_instability(std::size_t i, const char* quantity, double value,
                                       double limit) const;

  DemConfig config_;
  Particles p_;
  std::vector<Wall> walls_;
  std::vector<Wall> active_walls_;
  int n_species_ = 1;
  std::vector<ContactPairParams> pp_params_;
  std::vector<ContactPairParams> pw_params_;
  std::vector<PairRatios> pp_ratios_;
  std::vector<WallPlane> wall_planes_;
  PairList nl_;
  /// force sweep: incoming sums per particle (zero between steps; a threaded planar sweep's
  /// halo keeps its own sums there until the barrier) and the one-thread sweep's block buffer
  std::vector<double> in_fx_, in_fy_, in_mz_, block_buffer_;
  /// several threads: each thread's block buffer; planar (find_halo, for halo_threads_
  /// threads, 0: to be found): the ranges' first particles (and n), the halo per particle and
  /// per range
  std::vector<std::vector<double>> thread_buffers_;
  std::vector<std::int64_t> thread_begin_;
  std::vector<std::int64_t> halo_quiet_;  ///< per range: its quiet rows [b, e) (find_halo)
  std::vector<std::uint8_t> halo_;
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> halo_runs_;  // [b, e)
  int halo_threads_ = 0;
  /// per particle: touched a wall at the last evaluation (derived from the wall history)
  std::vector<std::uint8_t> wall_flag_;
  std::vector<double> whx_, why_, whz_;  ///< wall tangential history, [i * n_walls + w]
  std::function<void(DemSystem&)> hook_;
  double time_ = 0;
  std::int64_t step_ = 0;
  bool need_build_ = true;
  bool forces_valid_ = false;
  bool dt_checked_ = false;
  double max_radius_ = 0;
  double stiffness_scale_ = 1;
  bool one_radius_ = true;  ///< every particle has the same radius (the sweep's constants path)
};

}  // namespace fluidbed::dem
