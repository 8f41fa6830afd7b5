// The scene table and its typed Config (scene.hpp). References: the table itself (each row's
// default, range and field) and the TOML grammar; every check is exact.
#include "fluidbed/solver/scene.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <string>

using namespace fluidbed;

TEST_CASE("scene: every typed field holds its row's default, and set_value reaches the field",
          "[scene]") {
  const scene::Scene s;
  for (const auto& p : scene::params()) {
    INFO(p.key);
    CHECK(p.get(s.config()) == p.default_value);
  }
  // One field of each type, through the text path a user takes.
  scene::Scene t;
  t.set("fluid.nx=18");
  t.set("particles.seed=4294967295");
  t.set("box.width=0.004");
  t.set("dem.dt=2e-6");
  t.set("box.periodic_x=true");
  t.set("fluid.closure=\"beetstra\"");
  t.set("inlet.velocities=[1e-3, 2e-3]");
  CHECK(t.config().fluid.nx == 18);
  CHECK(t.config().particles.seed == 4294967295ULL);
  CHECK(t.config().box.width == 0.004);
  CHECK(t.config().dem.dt == 2e-6);
  CHECK(t.config().box.periodic_x);
  CHECK(t.config().fluid.closure == "beetstra");
  CHECK(t.config().inlet.velocities == std::vector<double>{1e-3, 2e-3});
  // [box] and [particles] reach the DEM's configuration.
  const auto dem = scene::dem_config(t.config());
  CHECK(dem.box_width == 0.004);
  CHECK(dem.periodic_x);
  CHECK(dem.species.at(0).E == t.config().particles.E);
}

TEST_CASE("scene: to_toml names each section once and reads back exactly", "[scene]") {
  for (const auto& name : scene::Scene::shipped()) {
    INFO(name);
    scene::Scene s = scene::Scene::named(name);
    s.set_value("inlet.velocities", std::vector<double>{0.1 / 3.0, 2.0 / 3.0}, "test");
    s.set_value("inlet.times", std::vector<double>{0.0, 1.0 / 7.0}, "test");
    s.set_value("run.duration", 0.1 + 0.2, "test");  // 0.30000000000000004
    const std::string text = s.to_toml();
    std::set<std::string> sections;
    std::size_t headers = 0;
    for (std::size_t at = 0; (at = text.find("\n[", at)) != std::string::npos; ++at, ++headers)
      sections.insert(text.substr(at + 1, text.find(']', at) - at));
    CHECK(sections.size() == headers);
    const scene::Scene back = scene::Scene::from_toml(text, name);
    for (const auto& p : scene::params()) {
      INFO(p.key);
      CHECK(back.value(p.key) == s.value(p.key));
    }
  }
}

TEST_CASE("scene: gravity is not a key", "[scene]") {
  CHECK_THROWS_WITH(scene::param("dem.gravity"), Catch::Contains("unknown scene key 'dem.gravity'"));
  CHECK(scene::dem_scene_key("gravity").empty());
  CHECK(scene::dem_scene_key("box_width") == "box.width");
}
