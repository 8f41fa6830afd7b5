#pragma once
// The property sweep (issue 44): default runs across materials, closures, voidage methods and
// bed geometries, each 0.05 s after packing; none may stop, the fluid-mass and momentum
// balances stay at round-off, and a bed below u_mf holds the closure's packed pressure drop.
// README.md beside this file gives the grid, the references and the tolerances.
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/material.hpp"

#include <string>
#include <vector>

namespace fluidbed::verify::sweep {

/// A material of the sweep: its fluid and particle, and where it sits in (Ar, rho_p/rho_f).
struct SweepMaterial {
  std::string name;
  theory::Material m;
};

/// The bed: a periodic one-column bed (fluid.nx = 1), a walled 2D bed, or a periodic 2D bed.
enum class Geometry { column, walled_2d, periodic_2d };
const char* geometry_name(Geometry g);

struct SweepPoint {
  SweepMaterial material;
  std::string closure;          ///< a registered closure
  std::string voidage_method;   ///< "exact" or "kernel"
  Geometry geometry = Geometry::column;
};

struct SweepOutcome {
  SweepPoint point;
  bool stopped = false;       ///< refused or stopped: the message in `message`
  std::string message;
  double dt_dem = 0;          ///< [s]
  int interval_start = 0, interval_min = 0;
  double max_mass_balance = 0, max_momentum_balance = 0;  ///< over every fluid step [-]
  double max_sample_mass_balance = 0, max_sample_momentum_balance = 0;  ///< over the samples [-]
  double max_coupling_number = 0;                          ///< [-]
  double drop_over_weight = 0;      ///< mean dp/W over the last 40 % of the samples [-]
  double expected_drop_over_weight = 0;  ///< the closure's packed branch at the run's eps0 [-]
  double eps0 = 0;
  double wall_s = 0;
};

/// Six materials spanning Ar 1e-2 to 1e4 and rho_p/rho_f 1.2 to 2000 (liquids and gases).
const std::vector<SweepMaterial>& materials();
/// Every material x every registered closure x both voidage methods x the three geometries.
std::vector<SweepPoint> full_grid();
/// The CTest's share: every material with every closure once, the six (method, geometry)
/// pairs taken in turn, offset per material (a Latin assignment: each pair meets each material
/// and, over the materials, every closure).
std::vector<SweepPoint> reduced_grid();
/// The scene of a point (the water-glass scene's defaults for everything the point leaves).
scene::Scene sweep_scene(const SweepPoint& p);
/// Runs a point for `duration` after packing (packed beds shared through `pack_cache`).
SweepOutcome run_point(const SweepPoint& p, const std::string& pack_cache, double duration = 0.05);

}  // namespace fluidbed::verify::sweep
