#pragma once
// The fluid-particle material: what every drag closure and the Particle Bed Model need.
#include <string>
#include <string_view>
#include <vector>

namespace fluidbed::theory {

/// A monodisperse suspension of spheres in a Newtonian fluid. SI units.
struct Material {
  double d = 0;      ///< particle diameter [m], (0, 0.1]
  double rho_p = 0;  ///< particle density [kg m^-3], > rho_f for a bed
  double rho_f = 0;  ///< fluid density [kg m^-3], (0, 1e5)
  double mu = 0;     ///< fluid dynamic viscosity [Pa s], (0, 10]

  double volume() const;           ///< V_p = pi d^3 / 6 [m^3]
  double buoyant_weight() const;   ///< W = (rho_p - rho_f) g V_p [N]
  double archimedes() const;       ///< Ar = rho_f (rho_p - rho_f) g d^3 / mu^2 [-]
  double reynolds(double U_slip) const;  ///< Re_p = rho_f d U_slip / mu, U_slip superficial
  double stokes_drag_scale() const;      ///< 3 pi mu d [N s m^-1]
};

/// Throws std::invalid_argument naming the key, the value and the allowed range when any
/// property is outside its range (including rho_p <= rho_f: a bed must sink).
void validate(const Material& m);

/// A named material with the paper's packed voidage, from Tables 1 and 2 (with the errata of
/// shared/spec/README.md: air viscosity 1.8e-5 Pa s).
struct Preset {
  std::string_view name;
  std::string_view description;
  Material material;
  double eps0;  ///< packed-bed voidage quoted by the paper [-]
};

/// `water-glass` (Table 1) and `alumina-air` (Table 2).
const std::vector<Preset>& presets();
/// Throws std::invalid_argument listing the known names when `name` is not a preset.
const Preset& preset(std::string_view name);

}  // namespace fluidbed::theory
