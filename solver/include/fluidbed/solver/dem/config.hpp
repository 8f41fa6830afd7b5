#pragma once
// DEM configuration: every parameter declared once, with unit, default, allowed range and doc
// string (the ParamSpec table, dem_param_specs()).
#include "contact_geometry.hpp"
#include "damping.hpp"
#include "packing.hpp"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fluidbed::dem {

/// One particle species (material of a set of particles).
struct Species {
  double density = 2500;  ///< rho_p [kg/m^3], (0, 1e5]
  double E = 1e8;         ///< Young's modulus [Pa], (0, 1e12]
  double nu = 0.25;       ///< Poisson ratio [-], [0, 0.5)
};

/// All scalar settings of a DEM run. Defaults: Table 1 of the paper (water-glass).
/// Box: x in [0, box_width], y in [0, box_height] (gravity along -y), z in
/// [-box_depth/2, box_depth/2]. Walls: bottom y=0, sides x=0 and x=W (unless periodic_x),
/// porous top grid y=H (if top_grid), front/back z=+-D/2 (full3d mode only).
struct DemConfig {
  Mode mode = Mode::planar;
  double dt = 1e-5;            ///< [s]
  double box_width = 0.018;    ///< [m]
  double box_height = 0.08;    ///< [m]
  double box_depth = 2e-4;     ///< [m]
  bool periodic_x = false;     ///< periodic across the width instead of side walls
  bool top_grid = true;        ///< porous top grid at y = box_height (stops particles)
  double gravity = 9.81;       ///< |g| [m/s^2] along -y (fluidbed::theory::g)
  double E_wall = 1e8;         ///< [Pa]
  double nu_wall = 0.25;       ///< [-]
  double restitution_pp = 0.9; ///< particle-particle e [-]
  double friction_pp = 0.3;    ///< particle-particle mu [-]
  double restitution_pw = 0.9; ///< particle-wall e [-]
  double friction_pw = 0.3;    ///< particle-wall mu [-]
  double skin_ratio = 0.2;     ///< Verlet skin / largest diameter [-]
  double max_speed = 50;       ///< instability threshold on |v| [m/s]
  double max_overlap_ratio = 0.25;  ///< instability threshold on delta / min(R_i, R_j) [-]
  double impact_speed = 0;     ///< characteristic impact speed [m/s]; 0: sqrt(2 g box_height)
  double dt_safety = 0.9;      ///< allowed omega*dt = dt_safety * Verlet limit [-]
  bool allow_unstable_dt = false;  ///< skip the time-step refusal (stability studies)
  /// Below this many particles the loops run serially (OpenMP start-up and barriers cost more
  /// than they save; oversubscribed cores make them cost milliseconds). Results are identical
  /// either way. Range [0, inf).
  int parallel_min_particles = 4096;
  DampingMapping damping_mapping = DampingMapping::calibrated;
  std::vector<Species> species = std::vector<Species>(1);  ///< species 0 is the default
};

/// One row of the parameter table.
struct ParamSpec {
  std::string_view key;
  std::string_view unit;
  double DemConfig::*member;
  double default_value;
  double min;
  double max;
  bool min_inclusive;
  bool max_inclusive;
  std::string_view doc;
};

/// The table of scalar parameters (key, unit, default, range, doc).
std::span<const ParamSpec> dem_param_specs();

/// Throws std::invalid_argument("dem: <key> = <value> <unit> outside allowed range ...") for
/// the first parameter out of range (species included). Called before any step runs.
void validate(const DemConfig& config);

/// A bed for the DEM alone (`fluidbed dem`, the benchmarks): the box, the particles and the
/// quoted packed voidage. Built from a scene file by scene::dem_scene() (scene.hpp): the shipped
/// scenes are the one definition of the paper's systems.
struct DemScene {
  std::string name;
  std::string description;
  DemConfig config;
  int n_particles = 0;
  double diameter = 0;     ///< [m]
  double eps0_paper = 0;   ///< packed voidage quoted by the source (scene.eps0_quoted) [-]
  PackingOptions packing;  ///< the scene's packing (scene::packing_options)
};

}  // namespace fluidbed::dem
