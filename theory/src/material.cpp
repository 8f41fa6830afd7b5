#include "fluidbed/theory/material.hpp"

#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/range_error.hpp"

#include <stdexcept>
#include <string>

namespace fluidbed::theory {

double Material::volume() const { return pi * d * d * d / 6.0; }
double Material::buoyant_weight() const { return (rho_p - rho_f) * g * volume(); }
double Material::archimedes() const { return rho_f * (rho_p - rho_f) * g * d * d * d / (mu * mu); }
double Material::reynolds(double U_slip) const { return rho_f * d * U_slip / mu; }
double Material::stokes_drag_scale() const { return 3.0 * pi * mu * d; }

namespace {
// Allowed ranges: wide enough for any fluidized bed, narrow enough to catch unit slips.
constexpr double d_max = 0.1;          // [m]
constexpr double rho_max = 1e5;        // [kg m^-3]
constexpr double mu_max = 10.0;        // [Pa s]
}  // namespace

void validate(const Material& m) {
  require_in_range("d", m.d, 0.0, d_max, "m", Bounds::open_closed);
  require_in_range("rho_f", m.rho_f, 0.0, rho_max, "kg/m^3", Bounds::open_open);
  require_in_range("rho_p", m.rho_p, m.rho_f, rho_max, "kg/m^3 (must exceed rho_f for a bed)",
                   Bounds::open_open);
  require_in_range("mu", m.mu, 0.0, mu_max, "Pa s", Bounds::open_closed);
}

const std::vector<Preset>& presets() {
  // The rows are generated from the shipped scene files, the one definition of each system
  // (theory/paper_systems.cmake).
  static const std::vector<Preset> table{
#include "paper_systems.inc"
  };
  return table;
}

const Preset& preset(std::string_view name) {
  std::string known;
  for (const auto& p : presets()) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + std::string(p.name);
  }
  throw std::invalid_argument("unknown preset '" + std::string(name) + "'; known: " + known);
}

}  // namespace fluidbed::theory
