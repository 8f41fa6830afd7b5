#pragma once
// Scene files: every parameter of a run declared once, in one table (key, type, unit, default,
// allowed range or choices, doc string). The TOML reader, the `--set key=value` overrides, the
// validation and the generated reference (docs/scene-reference.md) all read that table.
//
// DEM parameters are not repeated here: the [box] extents and the [dem] section are generated
// from fluidbed::dem::dem_param_specs(), the DEM's own declarations. Each section's keys are
// contiguous in the table, so the TOML written by to_toml() names each section once.
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace fluidbed::scene {

enum class Type { number, integer, boolean, text, numbers };

using Value = std::variant<double, bool, std::string, std::vector<double>>;

struct Param {
  std::string key;   ///< "section.name"
  Type type;
  std::string unit;  ///< SI unit, "-" when dimensionless
  Value default_value;
  double min = 0, max = 0;            ///< numeric range (number, integer, each of numbers)
  bool min_inclusive = true, max_inclusive = true;
  std::vector<std::string> choices;   ///< allowed values of a text parameter (empty: free text)
  std::string doc;
};

/// The scene key of a DEM parameter (dem::dem_param_specs()): "box.width" for box_width,
/// "dem.dt" for dt; "" for gravity, which is not a scene key (theory::g acts on the fluid, the
/// buoyancy, the diagnostics and the PBM as well as on the DEM).
std::string dem_scene_key(std::string_view spec_key);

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

  double number(const std::string& key) const;
  int integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::string& text(const std::string& key) const;
  const std::vector<double>& numbers(const std::string& key) const;

  /// A key's value as TOML writes it (numbers in the shortest form that reads back exactly).
  std::string value_text(const std::string& key) const;

  /// The scene as TOML (every key), for the run folder: what was run, exactly.
  std::string to_toml() const;

 private:
  std::map<std::string, Value> values_;
};

/// Markdown reference of every parameter, generated from the table.
std::string reference_markdown();

}  // namespace fluidbed::scene
