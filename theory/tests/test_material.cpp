// Materials: derived numbers and validation.
#include "fluidbed/theory/material.hpp"

#include <catch2/catch.hpp>

using namespace fluidbed::theory;

TEST_CASE("presets reproduce Tables 1 and 2 with the errata", "[material]") {
  const auto& glass = preset("water-glass");
  CHECK(glass.material.d == 200e-6);
  CHECK(glass.material.mu == 1.3e-3);
  CHECK(glass.eps0 == 0.417);
  const auto& alumina = preset("alumina-air");
  CHECK(alumina.material.mu == 1.8e-5);  // erratum 1: Table 2 prints 1.8e-3
  CHECK(alumina.eps0 == 0.460);
  // Ar = rho_f (rho_p - rho_f) g d^3 / mu^2 = 1.205 * 998.795 * 9.81 * (70e-6)^3 / (1.8e-5)^2,
  // by hand 12.4992.
  CHECK(alumina.material.archimedes() == Approx(12.4992).epsilon(1e-4));
  CHECK_THROWS_WITH(preset("sand-air"),
                    Catch::Contains("sand-air") && Catch::Contains("water-glass"));
}

TEST_CASE("invalid materials are refused with key - value and range", "[material][errors]") {
  Material m = preset("water-glass").material;
  Material bad = m;
  bad.d = -1e-4;
  CHECK_THROWS_WITH(validate(bad), Catch::Contains("d = -0.0001") && Catch::Contains("(0, 0.1]"));
  bad = m;
  bad.rho_p = 900.0;  // lighter than water: no bed
  CHECK_THROWS_WITH(validate(bad), Catch::Contains("rho_p = 900") && Catch::Contains("rho_f"));
  bad = m;
  bad.mu = 0.0;
  CHECK_THROWS_WITH(validate(bad), Catch::Contains("mu = 0"));
  bad = m;
  bad.rho_f = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(validate(bad), Catch::Contains("rho_f = nan"));
  CHECK_NOTHROW(validate(m));
}
