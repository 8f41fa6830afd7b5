#include "fluidbed/solver/scene.hpp"

#include "fluidbed/solver/dem/config.hpp"
#include "fluidbed/theory/drag.hpp"
#include "fluidbed/theory/format.hpp"
#include "fluidbed/theory/material.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace fluidbed::scene {

namespace {

std::string fmt(double x) { return theory::format_number(x); }

std::vector<std::string> closure_names() {
  std::vector<std::string> v;
  for (const auto& c : theory::closure_list()) v.emplace_back(c.name);
  return v;
}

/// A typed field of Config and its key: FIELD(fluid, nx) is fluid.nx, stored in
/// Config::fluid.nx (the key is the field's name, spelt once).
struct Field {
  std::string key;
  std::function<Value(const Config&)> get;
  std::function<void(Config&, const Value&)> put;
};

template <class T>
Value to_value(const T& x) {
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string> ||
                std::is_same_v<T, std::vector<double>>)
    return x;
  else
    return static_cast<double>(x);
}

template <class T>
T from_value(const Value& v) {
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string> ||
                std::is_same_v<T, std::vector<double>>)
    return std::get<T>(v);
  else
    return static_cast<T>(std::get<double>(v));
}

template <class S, class T>
Field field(S Config::*section, T S::*member, std::string key) {
  return {std::move(key), [=](const Config& c) { return to_value(c.*section.*member); },
          [=](Config& c, const Value& v) { c.*section.*member = from_value<T>(v); }};
}

#define FIELD(section, name) \
  field(&Config::section, &decltype(Config::section)::name, #section "." #name)

Param row(Field f, Type type, std::string unit, Value def, double lo, double hi, bool lo_incl,
          bool hi_incl, std::vector<std::string> choices, std::string doc) {
  return {std::move(f.key), type,    std::move(unit),    std::move(def),  lo,
          hi,               lo_incl, hi_incl,            std::move(choices), std::move(doc),
          std::move(f.get), std::move(f.put)};
}
Param number(Field f, std::string unit, double def, double lo, double hi, std::string doc,
             bool lo_incl = true, bool hi_incl = true) {
  return row(std::move(f), Type::number, std::move(unit), def, lo, hi, lo_incl, hi_incl, {},
             std::move(doc));
}
Param integer(Field f, double def, double lo, double hi, std::string doc) {
  return row(std::move(f), Type::integer, "-", def, lo, hi, true, true, {}, std::move(doc));
}
Param flag(Field f, bool def, std::string doc) {
  return row(std::move(f), Type::boolean, "-", def, 0, 0, true, true, {}, std::move(doc));
}
Param text(Field f, std::string def, std::vector<std::string> choices, std::string doc) {
  return row(std::move(f), Type::text, "-", std::move(def), 0, 0, true, true, std::move(choices),
             std::move(doc));
}
Param numbers(Field f, std::string unit, std::vector<double> def, double lo, double hi,
              std::string doc) {
  return row(std::move(f), Type::numbers, std::move(unit), std::move(def), lo, hi, true, true, {},
             std::move(doc));
}

std::vector<Param> build_table() {
  const auto& glass = theory::preset("water-glass").material;
  std::vector<Param> t{
      text(FIELD(scene, name), "custom", {}, "name of the scene, recorded in every result"),
      text(FIELD(scene, description), "", {}, "one line describing the scene"),
      number(FIELD(scene, eps0_quoted), "-", 0, 0, 1,
             "packed voidage the scene's source quotes (Tables 1-2: 0.417, 0.460), shown beside "
             "the run's own eps0; it changes nothing in the run; 0: none", true, false),
      number(FIELD(material, d), "m", glass.d, 0, 0.1, "particle diameter", false, true),
      number(FIELD(material, rho_p), "kg/m^3", glass.rho_p, 0, 1e5,
             "particle density; must exceed material.rho_f", false, false),
      number(FIELD(material, rho_f), "kg/m^3", glass.rho_f, 0, 1e5, "fluid density", false, false),
      number(FIELD(material, mu), "Pa s", glass.mu, 0, 10, "fluid dynamic viscosity", false, true),
      integer(FIELD(particles, count), 15000, 1, 1e7, "number of particles"),
      integer(FIELD(particles, seed), 1, 0, 4294967295.0, "seed of the initial random velocities"),
      text(FIELD(particles, mode), "planar", {"planar", "full3d"},
           "planar: z locked, rotation about z only (the fast path); full3d: 3D motion between "
           "front and back walls one depth apart"),
      number(FIELD(particles, E), "Pa", 1e8, 0, 1e12, "particle Young's modulus", false, true),
      number(FIELD(particles, nu), "-", 0.25, 0, 0.5, "particle Poisson ratio", true, false),
      flag(FIELD(particles, frozen), false,
           "hold the particles fixed after packing (fixed-bed runs: the fluid moves alone)"),
      number(FIELD(packing, ke_ratio), "-", 1e-4, 0, 1,
             "settled when the mean kinetic energy per particle < ke_ratio m g d", false, true),
      number(FIELD(packing, max_time), "s", 5.0, 0, 1e3, "settling time limit", false, true),
      number(FIELD(packing, lattice_fill), "-", 0.98, 0, 1,
             "fraction of the box height the initial lattice may use (lower: shorter fall)",
             false, true),
      number(FIELD(packing, random_speed), "m/s", 0.05, 0, 10,
             "initial velocity components uniform in +- random_speed", true, true),
      number(FIELD(packing, settle_stiffness), "-", 1.0, 0, 1,
             "Young's moduli while the lattice falls, relative to the run's (then stiffened to "
             "them, damped, and at rest once more undamped); 1: the run's own contacts",
             false, true),
      number(FIELD(packing, damping_time), "s", 0.0, 0, 10,
             "time constant of the global viscous damping once the lattice has landed and "
             "while stiffening; 0: none", true, true),
      flag(FIELD(packing, allow_unsettled), false,
           "carry on when settling reaches packing.max_time before the bed is at rest (a dilute "
           "start that never settles, a test that places its particles itself); false: that is "
           "an error"),
  };
  const auto add_dem_rows = [&t](bool box) {
    for (const auto& spec : dem::dem_param_specs()) {
      const std::string key = dem_scene_key(spec.key);
      if (key.empty() || (key.rfind("box.", 0) == 0) != box) continue;
      // The box extents live in [box] (Config::box), the rest in [dem] (Config::dem, the
      // DEM's own struct, through the spec's member pointer).
      Field f{key, {}, {}};
      if (key == "box.width") f = FIELD(box, width);
      else if (key == "box.height") f = FIELD(box, height);
      else if (key == "box.depth") f = FIELD(box, depth);
      else if (box) throw std::logic_error("scene table: no [box] field for " + key);
      else
        f = {key, [m = spec.member](const Config& c) { return Value(c.dem.*m); },
             [m = spec.member](Config& c, const Value& v) { c.dem.*m = std::get<double>(v); }};
      t.push_back(number(std::move(f), std::string(spec.unit), spec.default_value, spec.min,
                         spec.max, std::string(spec.doc), spec.min_inclusive, spec.max_inclusive));
    }
  };
  add_dem_rows(true);
  for (auto& row : std::vector<Param>{
      flag(FIELD(box, periodic_x), false, "periodic across the width instead of side walls"),
      flag(FIELD(box, top_grid), true, "porous top grid at the box top: stops particles, not fluid"),
      flag(FIELD(dem, allow_unstable_dt), false,
           "start even when dem.dt exceeds the packed bed's contact stability limit; the run "
           "still stops where its contacts exceed the limit (stability studies)"),
       })
    t.push_back(std::move(row));
  add_dem_rows(false);
  for (auto& row : std::vector<Param>{
      flag(FIELD(fluid, enabled), true, "couple the fluid; false runs the DEM alone"),
      integer(FIELD(fluid, nx), 36, 1, 4096, "fluid cells across the width (1: a 1D column)"),
      integer(FIELD(fluid, ny), 100, 1, 65536, "fluid cells along the height"),
      text(FIELD(fluid, side_wall), "free-slip", {"free-slip", "no-slip"},
           "fluid condition on the side walls (ignored when box.periodic_x)"),
      text(FIELD(fluid, closure), "difelice", closure_names(), "drag closure (theory registry)"),
      text(FIELD(fluid, voidage_method), "exact", {"exact", "kernel"},
           "particle-to-cell weights: exact sphere-cell volumes, or a linear-hat kernel"),
      text(FIELD(fluid, pressure_solver), "lagged-cholesky",
           {"lagged-cholesky", "cholesky", "conjugate-gradient"},
           "pressure equation: conjugate gradients preconditioned by the exact factor of an "
           "earlier step's matrix (renewed once its growing iterations cost more per step than "
           "the mean of its cycle, factorisation included), to the mass-balance target; an "
           "exact factorisation every step "
           "(exact to round-off; costlier: on the paper's water grid a factorisation takes "
           "about 0.8 ms, the lagged solver's 4 iterations about 0.1 ms); or "
           "incomplete-Cholesky CG (slowest: 150 iterations there)"),
      number(FIELD(fluid, eps_floor), "-", 0.25, 0, 1, "lower limit of the cell voidage", false, false),
      number(FIELD(fluid, eps_ceiling), "-", 1.0, 0, 1, "upper limit of the cell voidage", false, true),
      integer(FIELD(coupling, interval), 0, 0, 1e6,
              "DEM steps per fluid step; 0: automatic, starting at coupling.relaxation_fraction "
              "times the particle relaxation time at the packed voidage, at most 0.9 x the "
              "fluid's clear-fluid explicit limit (convection at the top inlet velocity, viscous "
              "diffusion) and at most coupling.stability_fraction x the coupling's stability limit min_i a*(eps_i) m_i/K'_i "
              "of the packed bed in the initial flow, then at every fluid step at most 0.8 x the "
              "dt where the last step's explicit number reaches 1 and at most coupling.stability_fraction x the "
              "stability limit of the last step (coupling_stability.hpp: the pressure's response "
              "to the solid flux and the displaced fluid's inertia, lagged one fluid step)"),
      number(FIELD(coupling, relaxation_fraction), "-", 0.2, 0, 1,
             "dt_cfd as a fraction of the particle relaxation time (automatic interval)", false,
             true),
      number(FIELD(coupling, stability_fraction), "-", 0.35, 0, 1,
             "dt_cfd as a fraction of the coupling's stability limit min_i a*(eps_i) m_i/K'_i "
             "(automatic interval; beds oscillated from 0.4-0.8 of it, issue 44: "
             "verification/coupled/property_sweep; larger: fewer fluid steps)", false, true),
      number(FIELD(coupling, max_relaxation_fraction), "-", 1.0, 0, 2,
             "refuse dt_cfd above this fraction of the relaxation time (explicit drag on the "
             "particles over a fluid step is unstable beyond 2)", false, true),
      text(FIELD(inlet, profile), "step", {"step", "ramp"},
           "inlet schedule: hold each velocity from its time (step) or interpolate (ramp)"),
      numbers(FIELD(inlet, times), "s", {0.0}, 0, 1e6,
              "times of the inlet schedule points, increasing, the first 0"),
      numbers(FIELD(inlet, velocities), "m/s", {1.2e-3}, 0, 100,
              "superficial inlet velocities at inlet.times"),
      number(FIELD(run, duration), "s", 1.0, 0, 1e6, "simulated time after packing", true, true),
      number(FIELD(run, output_interval), "s", 1e-2, 0, 1e6, "time-series sampling interval", false,
             true),
      number(FIELD(run, snapshot_interval), "s", 0, 0, 1e6, "VTK snapshot interval; 0: first and last",
             true, true),
      number(FIELD(run, progress_interval), "s", 5.0, 0, 1e6, "wall-clock seconds between progress lines",
             false, true),
      number(FIELD(run, memory_limit), "B", 0, 0, 1e15,
             "refuse a run whose estimated memory (particles, neighbour lists, fluid fields and "
             "pressure matrix) exceeds this, before packing; 0: 80 % of the machine's memory",
             true, true),
      number(FIELD(run, time_limit), "s", 86400, 0, 1e9,
             "refuse a run whose estimated wall time for run.duration (200 ns per "
             "particle-step) exceeds this, before packing; 0: no limit",
             true, true),
      number(FIELD(run, checkpoint_interval), "s", 600, 0, 1e6,
             "wall-clock seconds between checkpoints of a run with --out (DIR/checkpoint/, "
             "`run --resume DIR`); one is always written at the end; 0: only at the end",
             true, true),
      integer(FIELD(run, threads), 0, 0, 1024,
              "threads for the particle loops; 0: automatic (the free cores at the start, one "
              "below 4096 particles, where threads cost more than they save); --threads sets it"),
       })
    t.push_back(std::move(row));
  return t;
}

const char* type_name(Type t) {
  switch (t) {
    case Type::number: return "number";
    case Type::integer: return "integer";
    case Type::boolean: return "boolean";
    case Type::text: return "string";
    case Type::numbers: return "array of numbers";
  }
  return "";
}

std::string exact(double x) { return theory::format_exact(x); }

std::string value_text(const Value& v) {
  if (auto d = std::get_if<double>(&v)) return exact(*d);
  if (auto b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (auto s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
  const auto& a = std::get<std::vector<double>>(v);
  std::string s = "[";
  for (std::size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + exact(a[i]);
  return s + "]";
}

std::filesystem::path scene_dir() { return FLUIDBED_SCENE_DIR; }

}  // namespace

std::string range_text(const Param& p) {
  if (p.type == Type::boolean) return "true, false";
  if (p.type == Type::text) {
    if (p.choices.empty()) return "any text";
    std::string s;
    for (const auto& c : p.choices) s += (s.empty() ? "" : ", ") + c;
    return s;
  }
  return std::string(p.min_inclusive ? "[" : "(") + fmt(p.min) + ", " + fmt(p.max) +
         (p.max_inclusive ? "]" : ")");
}

void check_number(const Param& p, double x, const std::string& source) {
  const bool lo = p.min_inclusive ? x >= p.min : x > p.min;
  const bool hi = p.max_inclusive ? x <= p.max : x < p.max;
  if (!std::isfinite(x) || !lo || !hi)
    throw std::invalid_argument(source + ": " + p.key + " = " + fmt(x) + " " + p.unit +
                                " is outside the allowed range " + range_text(p));
  if (p.type == Type::integer && x != std::floor(x))
    throw std::invalid_argument(source + ": " + p.key + " = " + fmt(x) + " must be an integer");
}

double parse_number(const std::string& text, const std::string& source) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty())
    throw std::invalid_argument(source + ": '" + text + "' is not a number");
  return x;
}

std::string dem_scene_key(std::string_view spec_key) {
  // Gravity acts on the fluid (hydrostatics), the buoyancy during packing, the diagnostics and
  // the PBM as well as on the DEM; all of them use theory::g, so it is not a scene key.
  if (spec_key == "gravity") return "";
  if (spec_key.rfind("box_", 0) == 0) return "box." + std::string(spec_key.substr(4));
  return "dem." + std::string(spec_key);
}

const std::vector<Param>& params() {
  static const std::vector<Param> table = [] {
    auto t = build_table();
    std::vector<std::string> seen;  // each section once, in one block (to_toml relies on it)
    for (const auto& p : t) {
      const std::string sec = p.key.substr(0, p.key.find('.'));
      if (seen.empty() || seen.back() != sec) {
        if (std::find(seen.begin(), seen.end(), sec) != seen.end())
          throw std::logic_error("scene table: section [" + sec + "] is split (at " + p.key + ")");
        seen.push_back(sec);
      }
    }
    return t;
  }();
  return table;
}

const Param& param(std::string_view key) {
  for (const auto& p : params())
    if (p.key == key) return p;
  const std::string section(key.substr(0, key.find('.')));
  std::string known;
  for (const auto& p : params())
    if (p.key.rfind(section + ".", 0) == 0) known += (known.empty() ? "" : ", ") + p.key;
  throw std::invalid_argument("unknown scene key '" + std::string(key) + "'" +
                              (known.empty() ? "; sections: scene, material, particles, packing, "
                                               "box, dem, fluid, coupling, inlet, run"
                                             : "; keys of [" + section + "]: " + known));
}

Scene::Scene() {
  for (const auto& p : params()) p.put(config_, p.default_value);
}

Value Scene::value(const std::string& key) const { return param(key).get(config_); }

theory::Material material(const Config& c) {
  return {c.material.d, c.material.rho_p, c.material.rho_f, c.material.mu};
}

dem::DemConfig dem_config(const Config& s) {
  dem::DemConfig c = s.dem;
  c.box_width = s.box.width;
  c.box_height = s.box.height;
  c.box_depth = s.box.depth;
  c.periodic_x = s.box.periodic_x;
  c.top_grid = s.box.top_grid;
  c.mode = s.particles.mode == "planar" ? dem::Mode::planar : dem::Mode::full3d;
  c.species = {dem::Species{s.material.rho_p, s.particles.E, s.particles.nu}};
  return c;
}

void Scene::set_value(const std::string& key, const Value& v, const std::string& source) {
  const Param& p = param(key);
  Value stored = v;
  switch (p.type) {
    case Type::number:
    case Type::integer: {
      const double* x = std::get_if<double>(&v);
      if (!x) throw std::invalid_argument(source + ": " + key + " must be a " + type_name(p.type));
      check_number(p, *x, source);
      break;
    }
    case Type::boolean:
      if (!std::holds_alternative<bool>(v))
        throw std::invalid_argument(source + ": " + key + " must be true or false");
      break;
    case Type::text: {
      const std::string* s = std::get_if<std::string>(&v);
      if (!s) throw std::invalid_argument(source + ": " + key + " must be a string");
      if (!p.choices.empty() && std::find(p.choices.begin(), p.choices.end(), *s) == p.choices.end())
        throw std::invalid_argument(source + ": " + key + " = '" + *s +
                                    "' is not allowed; choose one of: " + range_text(p));
      break;
    }
    case Type::numbers: {
      const auto* a = std::get_if<std::vector<double>>(&v);
      if (const double* x = std::get_if<double>(&v)) stored = std::vector<double>{*x};
      else if (!a) throw std::invalid_argument(source + ": " + key + " must be an array of numbers");
      for (double x : std::get<std::vector<double>>(stored)) check_number(p, x, source);
      break;
    }
  }
  p.put(config_, stored);
}

Scene Scene::from_toml(std::string_view text_in, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text_in, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << source << ": TOML error: " << e.description() << " at line " << e.source().begin.line;
    throw std::invalid_argument(s.str());
  }
  if (root.empty())
    throw std::invalid_argument(source + ": the scene sets no key; an empty scene would run "
                                "every default (15000 particles). Start from a shipped scene: "
                                "fluidbed scene --print water-glass");
  Scene scene;
  for (const auto& [section, node] : root) {
    const auto* table = node.as_table();
    if (!table)
      throw std::invalid_argument(source + ": top-level key '" + std::string(section.str()) +
                                  "' must be a [section]");
    for (const auto& [name, value] : *table) {
      const std::string key = std::string(section.str()) + "." + std::string(name.str());
      const Param& p = param(key);  // unknown keys are errors
      Value v;
      if (value.is_floating_point()) v = *value.value<double>();
      else if (value.is_integer()) v = static_cast<double>(*value.value<std::int64_t>());
      else if (value.is_boolean()) v = *value.value<bool>();
      else if (value.is_string()) v = *value.value<std::string>();
      else if (const auto* arr = value.as_array()) {
        std::vector<double> a;
        for (const auto& el : *arr) {
          const auto x = el.value<double>();
          if (!x) throw std::invalid_argument(source + ": " + key + " must hold numbers only");
          a.push_back(*x);
        }
        v = a;
      } else {
        throw std::invalid_argument(source + ": " + key + " has an unsupported type; expected " +
                                    type_name(p.type));
      }
      scene.set_value(key, v, source);
    }
  }
  return scene;
}

Scene Scene::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read scene file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_toml(ss.str(), path);
}

std::vector<std::string> Scene::shipped() {
  std::vector<std::string> names;
  if (std::filesystem::is_directory(scene_dir()))
    for (const auto& e : std::filesystem::directory_iterator(scene_dir()))
      if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

Scene Scene::named(const std::string& name_or_path) {
  if (std::filesystem::exists(name_or_path) && !std::filesystem::is_directory(name_or_path))
    return from_file(name_or_path);
  const auto path = scene_dir() / (name_or_path + ".toml");
  if (std::filesystem::exists(path)) return from_file(path.string());
  std::string known;
  for (const auto& n : shipped()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("scene '" + name_or_path +
                              "' is neither a file nor a shipped scene; shipped: " + known);
}

void Scene::set(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos)
    throw std::invalid_argument("--set expects key=value, got '" + std::string(assignment) + "'");
  const std::string key(assignment.substr(0, eq));
  auto trim = [](std::string v) {
    const auto b = v.find_first_not_of(" \t"), e = v.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
  };
  // TOML spellings are accepted as well: "text" or 'text', [a, b, c].
  std::string raw = trim(std::string(assignment.substr(eq + 1)));
  auto unwrap = [&](char open, char close) {
    if (raw.size() >= 2 && raw.front() == open && raw.back() == close)
      raw = trim(raw.substr(1, raw.size() - 2));
  };
  const Param& p = param(key);
  const std::string source = "--set " + key;
  auto parse_double = [&](const std::string& s) { return parse_number(s, source); };
  switch (p.type) {
    case Type::number:
    case Type::integer: set_value(key, parse_double(raw), source); break;
    case Type::boolean:
      if (raw != "true" && raw != "false")
        throw std::invalid_argument(source + ": '" + raw + "' must be true or false");
      set_value(key, raw == "true", source);
      break;
    case Type::text:
      unwrap('"', '"');
      unwrap('\'', '\'');
      set_value(key, raw, source);
      break;
    case Type::numbers: {
      unwrap('[', ']');
      std::vector<double> a;
      std::stringstream ss(raw);
      std::string item;
      while (std::getline(ss, item, ',')) a.push_back(parse_double(trim(item)));
      set_value(key, a, source);
      break;
    }
  }
}

std::string Scene::value_text(const std::string& key) const {
  return fluidbed::scene::value_text(value(key));
}

std::string Scene::to_toml() const {
  std::string out, section;
  for (const auto& p : params()) {
    const std::string sec = p.key.substr(0, p.key.find('.'));
    if (sec != section) {
      out += (section.empty() ? "" : "\n") + std::string("[") + sec + "]\n";
      section = sec;
    }
    out += p.key.substr(p.key.find('.') + 1) + " = " + fluidbed::scene::value_text(p.get(config_)) + "\n";
  }
  return out;
}

dem::PackingOptions packing_options(const Config& c) {
  dem::PackingOptions pack;
  pack.n_particles = c.particles.count;
  pack.radius = 0.5 * c.material.d;
  pack.seed = static_cast<std::uint64_t>(c.particles.seed);
  pack.ke_ratio = c.packing.ke_ratio;
  pack.max_time = c.packing.max_time;
  pack.lattice_fill = c.packing.lattice_fill;
  pack.random_speed = c.packing.random_speed;
  pack.settle_stiffness = c.packing.settle_stiffness;
  pack.damping_time = c.packing.damping_time;
  return pack;
}

dem::DemScene dem_scene(const std::string& name_or_path) {
  const Scene s = Scene::named(name_or_path);
  const Config& c = s.config();
  dem::DemScene d;
  d.name = c.scene.name;
  d.description = c.scene.description;
  d.config = dem_config(c);
  d.n_particles = c.particles.count;
  d.diameter = c.material.d;
  d.eps0_paper = c.scene.eps0_quoted;
  d.packing = packing_options(c);
  return d;
}

std::string reference_markdown() {
  std::string out =
      "# Scene-file reference\n\n"
      "Generated by `fluidbed scene --reference` from the parameter table in "
      "`solver/src/scene.cpp` (the [dem] rows from `dem_param_specs()`); a test checks that this "
      "file matches it. Units are SI. An unknown key, a wrong type or a value outside its range "
      "is an error naming the key, the value and the allowed range.\n";
  std::string section;
  for (const auto& p : params()) {
    const std::string sec = p.key.substr(0, p.key.find('.'));
    if (sec != section) {
      out += "\n## [" + sec + "]\n\n| key | type | unit | default | allowed | description |\n"
             "|---|---|---|---|---|---|\n";
      section = sec;
    }
    out += "| `" + p.key.substr(p.key.find('.') + 1) + "` | " + type_name(p.type) + " | " +
           p.unit + " | `" + fluidbed::scene::value_text(p.default_value) + "` | " + range_text(p) + " | " + p.doc +
           " |\n";
  }
  return out;
}

}  // namespace fluidbed::scene
