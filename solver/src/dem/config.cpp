#include "fluidbed/solver/dem/config.hpp"

#include "fluidbed/solver/dem/walls.hpp"
#include "fluidbed/theory/constants.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fluidbed::dem {

namespace {

// Defaults of the table: the contact parameters of Tables 1-2 (the same for both systems).
constexpr double paper_E = 1e8;             // particle and wall Young's modulus [Pa]
constexpr double paper_nu = 0.25;           // Poisson ratio [-]
constexpr double paper_e = 0.9;             // restitution [-]
constexpr double paper_mu = 0.3;            // friction [-]

const std::array<ParamSpec, 16> specs{{
    // key, unit, member, default, min, max, min incl., max incl., doc
    {"dt", "s", &DemConfig::dt, 1e-5, 0, 1e-2, false, true, "DEM time step"},
    {"box_width", "m", &DemConfig::box_width, 0.018, 0, 10, false, true, "box extent along x"},
    {"box_height", "m", &DemConfig::box_height, 0.08, 0, 10, false, true,
     "box extent along y (gravity along -y); top grid at this height"},
    {"box_depth", "m", &DemConfig::box_depth, 2e-4, 0, 10, false, true,
     "box extent along z (front/back walls at +-depth/2 in full3d mode)"},
    {"gravity", "m/s^2", &DemConfig::gravity, theory::g, 0, 1e3, true, true, "|g| along -y"},
    {"E_wall", "Pa", &DemConfig::E_wall, paper_E, 0, 1e12, false, true, "wall Young's modulus"},
    {"nu_wall", "-", &DemConfig::nu_wall, paper_nu, 0, 0.5, true, false, "wall Poisson ratio"},
    {"restitution_pp", "-", &DemConfig::restitution_pp, paper_e, restitution_min, 1, true, true,
     "particle-particle restitution coefficient"},
    {"friction_pp", "-", &DemConfig::friction_pp, paper_mu, 0, 10, true, true,
     "particle-particle Coulomb friction coefficient"},
    {"restitution_pw", "-", &DemConfig::restitution_pw, paper_e, restitution_min, 1, true, true,
     "particle-wall restitution coefficient"},
    {"friction_pw", "-", &DemConfig::friction_pw, paper_mu, 0, 10, true, true,
     "particle-wall Coulomb friction coefficient"},
    {"skin_ratio", "-", &DemConfig::skin_ratio, 0.2, 0, 2, false, true,
     "Verlet skin as a fraction of the largest diameter"},
    {"max_speed", "m/s", &DemConfig::max_speed, 50, 0, 1e6, false, true,
     "instability threshold: a run stops when |v| exceeds it"},
    {"max_overlap_ratio", "-", &DemConfig::max_overlap_ratio, 0.25, 0, 1, false, true,
     "instability threshold: a run stops when delta/min(R_i,R_j) exceeds it"},
    {"impact_speed", "m/s", &DemConfig::impact_speed, 0, 0, 1e3, true, true,
     "characteristic impact speed of the report (0: sqrt(2 g box_height))"},
    {"dt_safety", "-", &DemConfig::dt_safety, 0.9, 0, 1, false, true,
     "allowed omega*dt as a fraction of the velocity-Verlet limit"},
}};

[[noreturn]] void out_of_range(std::string_view key, double value, std::string_view unit,
                               std::string_view range) {
  std::ostringstream os;
  os << "dem: " << key << " = " << value << " " << unit << " is outside the allowed range "
     << range;
  throw std::invalid_argument(os.str());
}

void check(std::string_view key, double value, std::string_view unit, double lo, double hi,
           bool lo_inclusive, bool hi_inclusive) {
  const bool ok = std::isfinite(value) && (lo_inclusive ? value >= lo : value > lo) &&
                  (hi_inclusive ? value <= hi : value < hi);
  if (!ok) {
    std::ostringstream range;
    range << (lo_inclusive ? "[" : "(") << lo << ", " << hi << (hi_inclusive ? "]" : ")");
    out_of_range(key, value, unit, range.str());
  }
}

}  // namespace

std::span<const ParamSpec> dem_param_specs() { return specs; }

void validate(const DemConfig& c) {
  for (const ParamSpec& s : dem_param_specs()) {
    check(s.key, c.*(s.member), s.unit, s.min, s.max, s.min_inclusive, s.max_inclusive);
  }
  if (c.parallel_min_particles < 0)
    throw std::invalid_argument("dem: parallel_min_particles = " +
                                std::to_string(c.parallel_min_particles) +
                                " is outside the allowed range [0, inf)");
  if (c.species.empty())
    throw std::invalid_argument("dem: species: at least one species is required (got 0)");
  for (std::size_t k = 0; k < c.species.size(); ++k) {
    const std::string prefix = "species[" + std::to_string(k) + "].";
    check(prefix + "density", c.species[k].density, "kg/m^3", 0, 1e5, false, true);
    check(prefix + "E", c.species[k].E, "Pa", 0, 1e12, false, true);
    check(prefix + "nu", c.species[k].nu, "-", 0, 0.5, true, false);
  }
}

std::vector<Wall> box_walls(const DemConfig& c) {
  std::vector<Wall> w;
  w.push_back({"bottom", 0, 1, 0, 0, false, false});
  if (!c.periodic_x) {
    w.push_back({"left", 1, 0, 0, 0, false, false});
    w.push_back({"right", -1, 0, 0, -c.box_width, false, false});
  }
  if (c.top_grid) w.push_back({"top_grid", 0, -1, 0, -c.box_height, true, false});
  w.push_back({"front", 0, 0, 1, -0.5 * c.box_depth, false, true});
  w.push_back({"back", 0, 0, -1, -0.5 * c.box_depth, false, true});
  return w;
}

}  // namespace fluidbed::dem
