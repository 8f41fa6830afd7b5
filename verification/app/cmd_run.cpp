// `fluidbed run SCENE --out DIR`: a coupled DEM-CFD run of a shipped scene or a scene file;
// `fluidbed scene`: list, print and document scenes.
#include "subcommand.hpp"

#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/scene.hpp"

#include "fluidbed/theory/format.hpp"
#include "fluidbed/theory/range_error.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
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
  std::string pack_cache;
  std::string resume;
};

/// The output folder, created and written to before any packing: a run that cannot write its
/// results is refused at once, not after minutes of packing.
void require_writable(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path probe = fs::path(dir) / ".fluidbed-write-test";
  {
    std::ofstream f(probe);
    f << "x";
    if (ec || !f.good())
      throw std::invalid_argument("--out " + dir + ": cannot write there" +
                                  (ec ? " (" + ec.message() + ")" : std::string()));
  }
  fs::remove(probe, ec);
}

int resume_run(const RunOptions& o) {
  // DIR's own scene, exactly what ran there; only run.* keys may change.
  if (!o.scene.empty() || !o.from.empty() || !o.out.empty())
    throw std::invalid_argument("--resume " + o.resume +
                                ": give no scene, --from or --out; the run goes on in its folder "
                                "with the scene it ran (" + o.resume + "/scene.toml)");
  const std::string scene_file = o.resume + "/scene.toml";
  if (!std::filesystem::exists(scene_file))
    throw std::invalid_argument("--resume " + o.resume + ": not a run folder (no scene.toml)");
  scene::Scene s = scene::Scene::from_file(scene_file);
  // The time the checkpoint holds (a killed run's scene.toml names the end it was heading for).
  const auto info_file = std::filesystem::path(o.resume) / "checkpoint" / "checkpoint.json";
  if (!std::filesystem::exists(info_file))
    throw std::invalid_argument("--resume " + o.resume + ": no checkpoint there (" +
                                info_file.string() + "; a run with --out writes one at its end "
                                "and every run.checkpoint_interval s)");
  nlohmann::json info;
  std::ifstream(info_file) >> info;
  const double reached = info.at("t").get<double>();
  for (const auto& a : o.sets) {
    if (a.rfind("run.", 0) != 0)
      throw std::invalid_argument("--resume: --set " + a +
                                  ": only run.* keys may change on a resume (the physics is the "
                                  "checkpoint's)");
    s.set(a);
  }
  if (o.threads) s.set("run.threads=" + std::to_string(*o.threads));
  if (!o.duration || !(*o.duration > reached))
    throw std::invalid_argument(
        "--resume " + o.resume + ": --duration is the end time of the extended run; it must "
        "exceed the time the run reached, " + theory::format_number(reached) + " s (got " +
        (o.duration ? theory::format_number(*o.duration) : std::string("none")) + ")");
  theory::require_in_range("--duration", *o.duration, reached, 1e6, "s");
  s.set_value("run.duration", *o.duration - reached, "--resume");  // for the time estimate
  require_writable(o.resume);
  CoupledRun run(s, !o.quiet, o.resume);
  run.load_checkpoint(o.resume);
  if (!o.quiet)
    std::printf("[resume] %s at t = %.6g s, extending to %.6g s\n", o.resume.c_str(), run.time(),
                *o.duration);
  run.run_until(*o.duration, o.resume);
  return 0;
}

int run_scene(const RunOptions& o) {
  if (!o.resume.empty()) return resume_run(o);
  if (o.scene.empty())
    throw std::invalid_argument("run: give a scene (a shipped name or a .toml file) or --resume DIR");
  scene::Scene s = scene::Scene::named(o.scene);
  for (const auto& a : o.sets) s.set(a);
  if (o.threads) s.set("run.threads=" + std::to_string(*o.threads));
  const double duration = o.duration ? *o.duration : s.config().run.duration;
  theory::require_in_range("--duration", duration, 0.0, 1e6, "s");
  s.set_value("run.duration", duration, "--duration");  // what runs (the time estimate uses it)
  if (!o.out.empty()) require_writable(o.out);
  std::string from = o.from;
  PackCacheEntry cache;
  if (!o.pack_cache.empty()) {
    if (!from.empty())
      throw std::invalid_argument("run: --from and --pack-cache exclude each other");
    require_writable(o.pack_cache);
    cache = pack_cache_entry(o.pack_cache, s);
    from = cache.from;
  }
  CoupledRun run(s, !o.quiet, from);
  if (!cache.store.empty()) {  // packed here: into the cache
    run.store_packed_bed(cache.store);
    if (!o.quiet) std::printf("[pack] cached in %s\n", cache.store.c_str());
  }
  run.run(duration, o.out);
  return 0;
}

struct SceneOptions {
  bool list = false, reference = false, output_reference = false;
  std::string print;
  std::vector<std::string> sets;
};

int scene_command_run(const SceneOptions& o) {
  if (o.reference) {
    std::cout << scene::reference_markdown();
    return 0;
  }
  if (o.output_reference) {
    std::cout << output_reference_markdown();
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
    std::printf("%-16s %s\n", n.c_str(), s.config().scene.description.c_str());
  }
  return 0;
}

}  // namespace

Subcommand run_command() {
  return {"run", "Coupled DEM-CFD run of a scene (shipped name or .toml file)",
          [](CLI::App& sub) -> std::function<int()> {
            auto o = std::make_shared<RunOptions>();
            sub.add_option("scene", o->scene, "scene name (fluidbed scene) or path to a .toml");
            sub.add_option("--out", o->out, "output folder (time series, VTK, summary.json)");
            sub.add_option("--duration", o->duration,
                           "simulated time [s] (default run.duration); with --resume, the end "
                           "time of the extended run");
            sub.add_option("--resume", o->resume,
                           "extend the run in folder DIR from its checkpoint (DIR/checkpoint/) "
                           "to --duration; bitwise the uninterrupted run");
            sub.add_option("--set", o->sets, "override a scene key: --set fluid.nx=18 (repeatable)");
            sub.add_flag("--quiet", o->quiet, "no progress lines");
            sub.add_option("--from", o->from,
                           "start from the packed bed of an earlier run folder (its packed.ckpt; "
                           "the packing keys must match)");
            sub.add_option("--pack-cache", o->pack_cache,
                           "folder of packed beds keyed by the packing keys and the commit: "
                           "reuse the scene's bed if there, else pack it and store it there")
                ->envname("FLUIDBED_PACK_CACHE");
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
            sub.add_flag("--output-reference", o->output_reference,
                         "print the run-folder reference: files, time-series columns, VTK fields");
            sub.add_option("--print", o->print, "print a scene with every key, as TOML");
            sub.add_option("--set", o->sets, "override keys before printing");
            return [o] { return scene_command_run(*o); };
          }};
}

}  // namespace fluidbed::app
