// The Particle Bed Model: the paper's theory numbers, limits and consistency, bad input.
#include "fluidbed/theory/pbm.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace fluidbed::theory;

namespace {
const Material alumina = preset("alumina-air").material;
const Material glass = preset("water-glass").material;
}  // namespace

TEST_CASE("paper: alumina u_mf - u_D (Di Felice closure)", "[pbm][paper]") {
  // Paper, gas-fluidized bed: u_mf = 3.9 mm/s at eps0 = 0.460 and 3.7 mm/s at 0.455;
  // tolerance 1.5 %: the paper prints two digits (spec README item 3 reproduces them to 1 %).
  CHECK(ParticleBed(alumina, "difelice", 0.460).u_mf() == Approx(3.9e-3).epsilon(0.015));
  CHECK(ParticleBed(alumina, "difelice", 0.455).u_mf() == Approx(3.7e-3).epsilon(0.015));
  // Fig. 5: u_D(0.455) = 34.6 mm/s from Eq. (8); 0.3 % covers the printed 3 digits.
  CHECK(ParticleBed(alumina, "difelice", 0.455).u_D(0.455) == Approx(34.6e-3).epsilon(0.003));
}

TEST_CASE("paper: minimum bubbling point - Richardson-Zaki criterion", "[pbm][paper]") {
  // Paper: eps_mb = 0.543, u_mb = 8.4 mm/s (spec README item 4: the Foscolo-Gibilaro criterion
  // with Richardson-Zaki and Khan-Richardson n). Tolerances: 0.003 in eps (printed digits plus
  // the unstated n correlation), 3 % in u_mb.
  const auto rz = foscolo_gibilaro_rz(alumina, 0.460);
  REQUIRE(rz.point.kind == BubblingPoint::Kind::crossing);
  CHECK(*rz.point.eps_mb == Approx(0.543).margin(0.003));
  CHECK(*rz.point.u_mb == Approx(8.4e-3).epsilon(0.03));
  // The PBM built on the richardson-zaki closure is the same criterion (to the root tolerance).
  const auto mb = ParticleBed(alumina, "richardson-zaki", 0.460).minimum_bubbling();
  REQUIRE(mb.kind == BubblingPoint::Kind::crossing);
  CHECK(*mb.eps_mb == Approx(*rz.point.eps_mb).margin(1e-8));
  CHECK(*mb.u_mb == Approx(*rz.point.u_mb).epsilon(1e-8));
}

TEST_CASE("Di Felice PBM: alumina bubbles below the RZ point - glass is stable", "[pbm][paper]") {
  // Spec README item 4: the PBM on the Di Felice closure gives a somewhat lower eps_mb; our
  // independent evaluation (spec README method) gives 0.5388 and 8.07 mm/s.
  const auto mb = ParticleBed(alumina, "difelice", 0.460).minimum_bubbling();
  REQUIRE(mb.kind == BubblingPoint::Kind::crossing);
  CHECK(*mb.eps_mb < 0.543);
  CHECK(*mb.eps_mb == Approx(0.5388).margin(5e-4));
  // Paper: glass in water expands homogeneously at every velocity.
  const auto glass_mb = ParticleBed(glass, "difelice", 0.417).minimum_bubbling();
  CHECK(glass_mb.kind == BubblingPoint::Kind::stable);
  CHECK_FALSE(glass_mb.eps_mb.has_value());
  CHECK(glass_mb.max_uK_over_uD < 0.5);
}

TEST_CASE("Geldart B powder bubbles from minimum fluidization", "[pbm]") {
  // 500 um sand in air is Geldart B (Geldart 1973): u_K >= u_D already at eps0.
  const Material sand{500e-6, 2600.0, 1.205, 1.8e-5};
  const ParticleBed bed(sand, "difelice", 0.42);
  const auto mb = bed.minimum_bubbling();
  CHECK(mb.kind == BubblingPoint::Kind::at_eps0);
  CHECK(*mb.eps_mb == 0.42);
  CHECK(*mb.u_mb == Approx(bed.u_mf()).epsilon(1e-14));
}

TEST_CASE("limits and consistency - every closure", "[pbm]") {
  for (const auto& info : closure_list()) {
    for (const Material& m : {alumina, glass}) {
      const ParticleBed bed(m, info.name, 0.45);
      INFO(info.name << " d=" << m.d);
      // U_eq(eps -> 1) -> u_t continuously: within 1e-5 at 1 - 1e-12 (Beetstra's 1.5 sqrt(phi)
      // term has an infinite slope at eps = 1 and contributes ~1.5e-6 there).
      CHECK(bed.U_eq(1.0 - 1e-12) == Approx(bed.u_t()).epsilon(1e-5));
      // Round trip eps_eq(U_eq(eps)) = eps to 1e-10, away from Gidaspow's jump at 0.8.
      for (double eps : {0.45, 0.55, 0.7, 0.9, 0.99}) {
        CHECK(bed.eps_eq(bed.U_eq(eps)) == Approx(eps).margin(1e-10));
        // u_K by GSL (implicit function theorem) against a central difference of U_eq with
        // h = 1e-6: truncation ~h^2 U''' and rounding ~1e-14/h, both below 1e-6 relative.
        const double h = 1e-6;
        const double fd = (bed.U_eq(eps + h) - bed.U_eq(eps - h)) / (2 * h);
        CHECK(bed.dU_eq_deps(eps) == Approx(fd).epsilon(1e-6));
      }
    }
  }
  // The Dallavalle terminal velocity is U_eq(1) of the Di Felice closure (same single-sphere law).
  CHECK(ParticleBed(alumina, "difelice", 0.46).u_t() ==
        Approx(dallavalle_terminal_velocity(alumina)).epsilon(1e-12));
  // Richardson-Zaki closure: U_eq(eps) = u_t eps^n exactly.
  const ParticleBed rz(glass, "richardson-zaki", 0.417);
  const double n = khan_richardson_n(glass.archimedes());
  for (double eps : {0.417, 0.6, 0.8})
    CHECK(rz.U_eq(eps) == Approx(rz.u_t() * std::pow(eps, n)).epsilon(1e-12));
}

TEST_CASE("wave and shock speeds", "[pbm]") {
  const ParticleBed bed(alumina, "difelice", 0.455);
  // Eq. (7) and spec README item 8.
  CHECK(ParticleBed::surface_speed(1.2e-3, 1.5e-3) == Approx(0.3e-3).epsilon(1e-14));
  CHECK(bed.surface_speed_from_packed(6e-3) == Approx(6e-3 - bed.u_mf()).epsilon(1e-14));
  // A weak kinematic shock travels at the continuity wave speed u_K (Whitham 1974).
  const double eps = 0.5, U = bed.U_eq(eps);
  CHECK(bed.kinematic_shock_speed(eps, eps + 1e-6, U) == Approx(bed.u_K(eps)).epsilon(1e-5));
  CHECK(bed.kinematic_shock_speed(eps, eps, U) == Approx(bed.u_K(eps)).epsilon(1e-12));
}

TEST_CASE("fluidization curve: the packed branch", "[pbm]") {
  // Reference: Ergun's fixed-bed equation (S. Ergun, Chem. Eng. Prog. 48 (1952) 89-94),
  // dp/L = 150 mu (1-eps)^2 U/(eps^3 d^2) + 1.75 rho_f (1-eps) U^2/(eps^3 d), over the bed's
  // buoyant weight per volume (1 - eps) (rho_p - rho_f) g: the ergun closure must give it to
  // round-off. Both paper systems, Stokes (0.1 u_mf) to inertial (10 u_mf) velocities.
  constexpr double g = 9.81;
  for (const Material& m : {alumina, glass}) {
    const double eps0 = 0.43;
    const ParticleBed bed(m, "ergun", eps0);
    for (double f : {0.1, 0.5, 1.0, 3.0, 10.0}) {
      const double U = f * bed.u_mf();
      const double dp_per_L = 150.0 * m.mu * (1 - eps0) * (1 - eps0) * U / (std::pow(eps0, 3) * m.d * m.d) +
                              1.75 * m.rho_f * (1 - eps0) * U * U / (std::pow(eps0, 3) * m.d);
      const double W_per_L = (1 - eps0) * (m.rho_p - m.rho_f) * g;
      INFO("d = " << m.d << ", U/u_mf = " << f);
      CHECK(bed.packed_drop_over_weight(U) == Approx(dp_per_L / W_per_L).epsilon(1e-12));
    }
  }
  // Every closure: the packed line reaches the bed weight at u_mf = U_eq(eps0) (1e-12), and
  // packed_velocity_at inverts it (1e-10, Brent's tolerance).
  for (const char* closure : {"difelice", "richardson-zaki", "wen-yu", "ergun", "gidaspow",
                              "beetstra", "rong"}) {
    const ParticleBed bed(alumina, closure, 0.45);
    INFO(closure);
    CHECK(bed.packed_drop_over_weight(bed.u_mf()) == Approx(1.0).epsilon(1e-12));
    CHECK(bed.packed_drop_over_weight(0.0) == 0.0);
    for (double ratio : {0.2, 0.7, 1.0, 1.3})
      CHECK(bed.packed_velocity_at(ratio) == Approx([&] {
              // bisection to 1e-14 as the independent inverse
              double lo = 0, hi = 10 * bed.u_mf();
              for (int i = 0; i < 200; ++i) {
                const double mid = 0.5 * (lo + hi);
                (bed.packed_drop_over_weight(mid) < ratio ? lo : hi) = mid;
              }
              return 0.5 * (lo + hi);
            }()).epsilon(1e-10));
  }
  CHECK_THROWS_WITH(ParticleBed(alumina, "difelice", 0.45).packed_drop_over_weight(-1e-3),
                    Catch::Contains("U = -0.001") && Catch::Contains("outside the allowed range"));
  CHECK_THROWS_WITH(ParticleBed(alumina, "difelice", 0.45).packed_velocity_at(0.0),
                    Catch::Contains("ratio = 0") && Catch::Contains("outside the allowed range"));
}

TEST_CASE("bad input names the key - the value and the range", "[pbm][errors]") {
  CHECK_THROWS_WITH(ParticleBed(alumina, "difelice", 1.2),
                    Catch::Contains("eps0") && Catch::Contains("1.2") && Catch::Contains("1)"));
  CHECK_THROWS_WITH(ParticleBed(alumina, "nope", 0.45), Catch::Contains("nope"));
  const ParticleBed bed(alumina, "difelice", 0.46);
  CHECK_THROWS_WITH(bed.eps_eq(1.0), Catch::Contains("U = 1") && Catch::Contains("u_t"));
  CHECK_THROWS_WITH(bed.U_eq(0.0), Catch::Contains("eps = 0"));
}
