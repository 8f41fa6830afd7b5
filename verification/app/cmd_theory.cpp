// `fluidbed theory`: the Particle Bed Model for a preset or an explicit material, any closure.
#include "subcommand.hpp"
#include "theory_json.hpp"

#include "fluidbed/theory/drag.hpp"
#include "fluidbed/theory/pbm.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace fluidbed::app {

namespace {

using theory::BubblingPoint;

struct TheoryOptions {
  std::string preset;
  std::optional<double> d, rho_p, rho_f, mu, eps0;
  std::string closure = "difelice";
  bool json = false;
  bool list = false;
  int sweep = 0;
};

nlohmann::json opt(const std::optional<double>& x) {
  return x ? nlohmann::json(*x) : nlohmann::json(nullptr);
}

const char* kind_name(BubblingPoint::Kind k) {
  switch (k) {
    case BubblingPoint::Kind::at_eps0: return "bubbles from minimum fluidization";
    case BubblingPoint::Kind::crossing: return "homogeneous up to eps_mb";
    case BubblingPoint::Kind::stable: return "stable up to eps -> 1";
  }
  return "";
}

int list_closures() {
  std::printf("%-16s  %-10s  %-8s  %s\n", "name", "eps range", "Re max", "reference");
  for (const auto& c : theory::closure_list())
    std::printf("%-16s  %.2f-%.2f  %-8.0e  %s\n    form: %s\n", std::string(c.name).c_str(),
                c.eps_min, c.eps_max, c.Re_max, std::string(c.reference).c_str(),
                std::string(c.form).c_str());
  return 0;
}

}  // namespace

nlohmann::json theory_json(const theory::Material& m, const std::string& source,
                           const std::string& closure, double eps0, int sweep) {
  const theory::ParticleBed bed(m, closure, eps0);
  const auto mb = bed.minimum_bubbling();
  const auto rz = theory::foscolo_gibilaro_rz(m, eps0);
  nlohmann::json j{
      {"material", {{"source", source}, {"d", m.d}, {"rho_p", m.rho_p}, {"rho_f", m.rho_f},
                    {"mu", m.mu}, {"Ar", m.archimedes()}}},
      {"closure", closure},
      {"eps0", eps0},
      {"u_t", bed.u_t()},
      {"u_mf", bed.u_mf()},
      {"u_D_eps0", bed.u_D(eps0)},
      {"u_K_eps0", bed.u_K(eps0)},
      {"stability", kind_name(mb.kind)},
      {"eps_mb", opt(mb.eps_mb)},
      {"u_mb", opt(mb.u_mb)},
      {"max_uK_over_uD", mb.max_uK_over_uD},
      {"n_rz", rz.n},
      {"u_t_rz", rz.u_t},
      {"eps_mb_rz", opt(rz.point.eps_mb)},
      {"u_mb_rz", opt(rz.point.u_mb)},
  };
  if (sweep > 0) {
    // The curves the report draws: the equilibrium expansion and both wave speeds against
    // eps (Figs. 1 and 3). Fig. 5 has no theory curve: only its limit u_D(eps0) is theory.
    nlohmann::json sw{{"eps", nlohmann::json::array()}, {"U_eq", nlohmann::json::array()},
                      {"u_K", nlohmann::json::array()}, {"u_D", nlohmann::json::array()}};
    for (const auto& r : bed.sweep(sweep)) {
      sw["eps"].push_back(r.eps);
      sw["U_eq"].push_back(r.U_eq);
      sw["u_K"].push_back(r.u_K);
      sw["u_D"].push_back(r.u_D);
    }
    j["sweep"] = sw;
  }
  return j;
}

namespace {

int run_theory(const TheoryOptions& o) {
  if (o.list) return list_closures();
  theory::Material m;
  double eps0 = 0;
  std::string source;
  if (!o.preset.empty()) {
    const auto& p = theory::preset(o.preset);
    m = p.material;
    eps0 = p.eps0;
    source = std::string(p.name);
  } else {
    if (!o.d || !o.rho_p || !o.rho_f || !o.mu)
      throw std::invalid_argument(
          "give --preset NAME, or all of --d --rho-p --rho-f --mu (SI units)");
    source = "explicit";
  }
  if (o.d) m.d = *o.d;
  if (o.rho_p) m.rho_p = *o.rho_p;
  if (o.rho_f) m.rho_f = *o.rho_f;
  if (o.mu) m.mu = *o.mu;
  if (o.eps0) eps0 = *o.eps0;
  if (!o.eps0 && o.preset.empty())
    throw std::invalid_argument("--eps0 is required with an explicit material");

  const theory::ParticleBed bed(m, o.closure, eps0);
  const auto mb = bed.minimum_bubbling();
  const auto rz = theory::foscolo_gibilaro_rz(m, eps0);

  if (o.sweep > 0 && !o.json) {
    std::printf("# closure %s, eps0 %.4f\n# eps U_eq[m/s] u_K[m/s] u_D[m/s]\n",
                o.closure.c_str(), eps0);
    for (const auto& r : bed.sweep(o.sweep))
      std::printf("%.6f %.8e %.8e %.8e\n", r.eps, r.U_eq, r.u_K, r.u_D);
    return 0;
  }
  if (o.json) {
    const nlohmann::json j = theory_json(m, source, o.closure, eps0, o.sweep);
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  auto mm = [](const std::optional<double>& x) {
    return x ? std::to_string(*x * 1e3) + " mm/s" : std::string("-");
  };
  auto ee = [](const std::optional<double>& x) {
    return x ? std::to_string(*x) : std::string("- (stable)");
  };
  std::printf("Particle Bed Model, %s material, closure %s\n", source.c_str(), o.closure.c_str());
  std::printf("  d = %g m, rho_p = %g kg/m3, rho_f = %g kg/m3, mu = %g Pa s, Ar = %.4g\n", m.d,
              m.rho_p, m.rho_f, m.mu, m.archimedes());
  std::printf("  %-34s %.4f\n", "packed voidage eps0", eps0);
  std::printf("  %-34s %.4f mm/s\n", "terminal velocity u_t", bed.u_t() * 1e3);
  std::printf("  %-34s %.4f mm/s\n", "minimum fluidization u_mf(eps0)", bed.u_mf() * 1e3);
  std::printf("  %-34s %.4f mm/s\n", "kinematic wave u_K(eps0)", bed.u_K(eps0) * 1e3);
  std::printf("  %-34s %.4f mm/s   (Eq. 8)\n", "dynamic wave u_D(eps0)", bed.u_D(eps0) * 1e3);
  std::printf("  %-34s %s, max u_K/u_D = %.4f\n", "stability", kind_name(mb.kind),
              mb.max_uK_over_uD);
  std::printf("  %-34s %-12s %s\n", "", "this closure", "Richardson-Zaki closed form");
  std::printf("  %-34s %-12s %s\n", "minimum bubbling eps_mb", ee(mb.eps_mb).c_str(),
              ee(rz.point.eps_mb).c_str());
  std::printf("  %-34s %-12s %s\n", "minimum bubbling u_mb", mm(mb.u_mb).c_str(),
              mm(rz.point.u_mb).c_str());
  std::printf("  %-34s n = %.4f, u_t = %.4f mm/s\n", "Richardson-Zaki (Khan-Richardson)", rz.n,
              rz.u_t * 1e3);
  return 0;
}

}  // namespace

Subcommand theory_command() {
  return {"theory", "Particle Bed Model: u_t, u_mf, wave speeds, minimum bubbling point",
          [](CLI::App& sub) -> std::function<int()> {
            auto o = std::make_shared<TheoryOptions>();
            sub.add_option("--preset", o->preset, "water-glass or alumina-air (Tables 1-2)");
            sub.add_option("--d", o->d, "particle diameter [m]");
            sub.add_option("--rho-p", o->rho_p, "particle density [kg/m3]");
            sub.add_option("--rho-f", o->rho_f, "fluid density [kg/m3]");
            sub.add_option("--mu", o->mu, "fluid viscosity [Pa s]");
            sub.add_option("--eps0", o->eps0, "packed-bed voidage [-]");
            sub.add_option("--closure", o->closure, "drag closure (see --list-closures)");
            sub.add_flag("--json", o->json, "print one JSON object");
            sub.add_option("--sweep", o->sweep, "print N rows of eps, U_eq, u_K, u_D (with --json: add the curves to the object)");
            sub.add_flag("--list-closures", o->list, "list the registered drag closures");
            return [o] { return run_theory(*o); };
          }};
}

}  // namespace fluidbed::app
