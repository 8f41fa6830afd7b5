#pragma once
// Scene files: every parameter of a run declared once, in one table (key, type, unit, default,
// allowed range or choices, doc string, and the typed field it fills). The TOML reader, the
// `--set key=value` overrides, the validation, the typed Config and the generated reference
// (docs/scene-reference.md) all come from that table.
//
// DEM parameters are not repeated here: the [box] extents and the [dem] section are generated
// from fluidbed::dem::dem_param_specs(), the DEM's own declarations. Each section's keys are
// contiguous in the table, so the TOML written by to_toml() names each section once.
#include "fluidbed/solver/dem/config.hpp"
#include "fluidbed/theory/material.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace fluidbed::scene {

enum class Type { number, integer, boolean, text, numbers };

using Value = std::variant<double, bool, std::string, std::vector<double>>;

// The typed scene, one struct per section, each field named as its key. The values (defaults
// included) are set from the declaration table only: the structs declare no defaults of their
// own, so nothing here can drift from the table.
struct SceneSection {
  std::string name, description;
  double eps0_quoted;  ///< the packed voidage the scene's source quotes (0: none) [-]
};
struct MaterialSection {
  double d, rho_p, rho_f, mu;  ///< [m], [kg/m^3], [kg/m^3], [Pa s]
};
struct ParticlesSection {
  int count;
  std::uint64_t seed;
  std::string mode;  ///< "planar" or "full3d"
  double E, nu;      ///< [Pa], [-]
  bool frozen;
};
struct PackingSection {
  double ke_ratio, max_time, lattice_fill, random_speed;  ///< [-], [s], [-], [m/s]
  double settle_stiffness, damping_time;                  ///< [-], [s]
  bool allow_unsettled;
};
struct BoxSection {
  double width, height, depth;  ///< [m]
  bool periodic_x, top_grid;
};
struct FluidSection {
  bool enabled;
  int nx, ny;
  std::string side_wall, closure, voidage_method, pressure_solver;
  double eps_floor, eps_ceiling;
};
struct CouplingSection {
  int interval;
  double relaxation_fraction, max_relaxation_fraction, stability_fraction;
};
struct InletSection {
  std::string profile;
  std::vector<double> times, velocities;  ///< [s], [m/s]
};
struct RunSection {
  double duration, output_interval, snapshot_interval, progress_interval;  ///< [s]
  double memory_limit, time_limit, checkpoint_interval;                    ///< [B], [s], [s]
  int threads;
};
struct Config {
  SceneSection scene;
  MaterialSection material;
  ParticlesSection particles;
  PackingSection packing;
  BoxSection box;
  /// [dem]: the DEM's own settings (dem_param_specs()); its box extents, mode, walls and
  /// species are not read from here but from [box] and [particles] (dem_config()).
  dem::DemConfig dem;
  FluidSection fluid;
  CouplingSection coupling;
  InletSection inlet;
  RunSection run;
};

/// The scene's [material] as the theory's Material (d, rho_p, rho_f, mu).
theory::Material material(const Config& c);

/// The DEM configuration of a scene: [dem], the box of [box], the mode and the species of
/// [particles] with material.rho_p.
dem::DemConfig dem_config(const Config& c);

/// The packing of a scene: [packing] with particles.count, particles.seed and the radius
/// material.d / 2. The one translation of those keys (runs, fluidbed dem, the benchmarks).
dem::PackingOptions packing_options(const Config& c);

struct Param {
  std::string key;   ///< "section.name"
  Type type;
  std::string unit;  ///< SI unit, "-" when dimensionless
  Value default_value;
  double min = 0, max = 0;            ///< numeric range (number, integer, each of numbers)
  bool min_inclusive = true, max_inclusive = true;
  std::vector<std::string> choices;   ///< allowed values of a text parameter (empty: free text)
  std::string doc;
  std::function<Value(const Config&)> get;          ///< the field's value
  std::function<void(Config&, const Value&)> put;  ///< stores a checked value in the field
};

/// The scene key of a DEM parameter (dem::dem_param_specs()): "box.width" for box_width,
/// "dem.dt" for dt; "" for gravity, which is not a scene key (theory::g acts on the fluid, the
/// buoyancy, the diagnostics and the PBM as well as on the DEM).
std::string dem_scene_key(std::string_view spec_key);

/// A parameter's allowed values as the errors and the scene reference write them: "[a, b]" or
/// "(a, b]" for a number, the choices of a text, "true, false".
std::string range_text(const Param& p);
/// Throws std::invalid_argument "SOURCE: KEY = X UNIT is outside the allowed range RANGE" where x
/// is not finite or off p's range, and "... must be an integer" for an integer parameter.
void check_number(const Param& p, double x, const std::string& source);
/// The number a text spells ("0.3", "1e-4", all of it), else std::invalid_argument
/// "SOURCE: 'TEXT' is not a number".
double parse_number(const std::string& text, const std::string& source);

/// The declaration table, in reference order.
const std::vector<Param>& params();
const Param& param(std::string_view key);  ///< throws on an unknown key, listing its section

/// Values of every declared parameter. Built from defaults, then a scene file, then overrides.
class Scene {
 public:
  Scene();  ///< all defaults

  /// Reads a TOML file: each key must be declared, of the declared type and in range.
  static Scene from_file(const std::string& path);
  static Scene from_toml(std::string_view text, const std::string& source);
  /// A shipped scene by name (water-glass, alumina-air, ...) or a path to a .toml file.
  static Scene named(const std::string& name_or_path);
  /// Names of the shipped scenes.
  static std::vector<std::string> shipped();

  /// Applies "key=value" (value parsed by the declared type; numbers as a,b,c).
  void set(std::string_view assignment);
  void set_value(const std::string& key, const Value& v, const std::string& source);

  /// The typed scene: read parameters from here (scene.config().fluid.nx).
  const Config& config() const { return config_; }
  /// A key's value, for code that goes over the table (packing keys, resume checks).
  Value value(const std::string& key) const;

  /// A key's value as TOML writes it (numbers in the shortest form that reads back exactly).
  std::string value_text(const std::string& key) const;

  /// The scene as TOML (every key), for the run folder: what was run, exactly.
  std::string to_toml() const;

 private:
  Config config_;
};

/// The DEM-alone bed of a scene (a shipped name or a .toml path): [dem] with [box], the
/// particles of [particles] and [material], scene.eps0_quoted. Throws naming the shipped
/// scenes for an unknown name.
dem::DemScene dem_scene(const std::string& name_or_path);

/// Markdown reference of every parameter, generated from the table.
std::string reference_markdown();

}  // namespace fluidbed::scene
