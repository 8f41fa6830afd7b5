// `fluidbed run SCENE --out DIR`: a coupled DEM-CFD run of a shipped scene or a scene file;
// `fluidbed scene`: list, print and document scenes.
#include "subcommand.hpp"

#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/scene.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fluidbed::app {

namespace {

struct RunOptions {
  std::string scene;
  std::string out;
  std::optional<double> duration;
  std::vector<std::string> sets;
  bool quiet = false;
  std::optional<int> threads;
  std::string from;
};

int run_scene(const RunOptions& o) {
  scene::Scene s = scene::Scene::named(o.scene);
  for (const auto& a : o.sets) s.set(a);
  if (o.threads) s.set("run.threads=" + std::to_string(*o.threads));
  const double duration = o.duration ? *o.duration : s.number("run.duration");
  CoupledRun run(s, !o.quiet, o.from);
  run.run(duration, o.out);
  return 0;
}

struct SceneOptions {
  bool list = false, reference = false;
  std::string print;
  std::vector<std::string> sets;
};

int scene_command_run(const SceneOptions& o) {
  if (o.reference) {
    std::cout << scene::reference_markdown();
    return 0;
  }
  if (!o.print.empty()) {
    scene::Scene s = scene::Scene::named(o.print);
    for (const auto& a : o.sets) s.set(a);
    std::cout << s.to_toml();
    return 0;
  }
  for (const auto& n : scene::Scene::shipped()) {
    const auto s = scene::Scene::named(n);
    std::printf("%-16s %s\n", n.c_str(), s.text("scene.description").c_str());
  }
  return 0;
}

}  // namespace

Subcommand run_command() {
  return {"run", "Coupled DEM-CFD run of a scene (shipped name or .toml file)",
          [](CLI::App& sub) -> std::function<int()> {
            auto o = std::make_shared<RunOptions>();
            sub.add_option("scene", o->scene, "scene name (fluidbed scene) or path to a .toml")
                ->required();
            sub.add_option("--out", o->out, "output folder (time series, VTK, summary.json)");
            sub.add_option("--duration", o->duration, "simulated time [s] (default run.duration)");
            sub.add_option("--set", o->sets, "override a scene key: --set fluid.nx=18 (repeatable)");
            sub.add_flag("--quiet", o->quiet, "no progress lines");
            sub.add_option("--from", o->from,
                           "start from the packed bed of an earlier run folder (its packed.ckpt; "
                           "the packing keys must match)");
            sub.add_option("--threads", o->threads,
                           "threads for the particle loops (sets run.threads; 0: automatic)");
            return [o] { return run_scene(*o); };
          }};
}

Subcommand scene_command() {
  return {"scene", "List shipped scenes, print one as TOML, or the parameter reference",
          [](CLI::App& sub) -> std::function<int()> {
            auto o = std::make_shared<SceneOptions>();
            sub.add_flag("--list", o->list, "list the shipped scenes (default)");
            sub.add_flag("--reference", o->reference, "print the scene-file reference (Markdown)");
            sub.add_option("--print", o->print, "print a scene with every key, as TOML");
            sub.add_option("--set", o->sets, "override keys before printing");
            return [o] { return scene_command_run(*o); };
          }};
}

}  // namespace fluidbed::app
