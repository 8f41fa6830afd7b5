// The generic drive of a coupled run (drive(): sampling, fields, checkpoints and resume, shared
// pasts, a scenario's hooks) and the reading of a run's files back (time series, fields, plug).
#include "fluidbed/solver/version.hpp"
#include "fluidbed/theory/format.hpp"
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"
#include "scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>


namespace fluidbed::verification::detail {

using json = nlohmann::json;
namespace fs = std::filesystem;

/// Numbers in files that a rescore or a resume reads again: exact, so they read back bitwise.
std::string exact(double x) { return theory::format_exact(x); }

namespace {

using Clock = std::chrono::steady_clock;

/// A case's past for the cases that share it (CaseSpec::leaves_past): DIR/past/ holds
/// packed.ckpt, packed.json, checkpoint/, timeseries.csv, fields.csv and past.json.
constexpr const char* past_folder = "past";
constexpr const char* past_record = "past.json";

/// Where a case departs from the past it shares: a column's step, a rain-down's drop (the inlet
/// the run chooses from the plug).
double past_until(const CaseSpec& c) { return c.kind == Kind::rain_down ? c.t_drop : c.t_step; }

void read_plug(const fs::path& path, double t_max, Driven& d) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    PlugRow r;
    if (std::sscanf(line.c_str(), "%lf,%d,%lf,%lf,%lf", &r.t, &r.members, &r.volume,
                    &r.phi_interior, &r.thickness) == 5 && r.t <= t_max + 1e-12)
      d.plug.push_back(r);
  }
}

void read_files(const fs::path& csv_path, const fs::path& fields_path, double t_max, Driven& d) {
  // timeseries.csv by column name (the solver's format, sample_columns(); older folders wrote
  // the first seven of its columns under the same names).
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream hs(line);
    std::string n;
    while (std::getline(hs, n, ',')) names.push_back(n);
  }
  auto index = [&](const char* n) {
    const auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  const int it = index("t"), iu = index("U_in"), ih = index("bed_height"), ie = index("eps_bed"),
            is = index("eps_std"), ip = index("pressure_drop"), itop = index("top_particles_height");
  if (it < 0 || iu < 0 || ih < 0 || ie < 0 || is < 0 || ip < 0)
    throw std::runtime_error(csv_path.string() + ": not a fluidbed time series (header '" +
                             line + "')");
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() < names.size()) continue;
    Row r{v[it], v[iu], v[ih], v[ie], v[is], v[ip]};
    if (itop >= 0) r.H_top = v[itop];
    if (r.t <= t_max + 1e-12) d.rows.push_back(r);
  }
  std::ifstream fin(fields_path);
  while (std::getline(fin, line)) {
    std::istringstream ls(line);
    VoidageField f;
    char comma;
    ls >> f.t >> comma >> f.nx >> comma >> f.ny >> comma >> f.dx >> comma >> f.dy;
    double e;
    while (ls >> comma >> e) f.eps.push_back(e);
    if (f.t <= t_max + 1e-12) d.fields.push_back(std::move(f));
  }
}

/// A run's files in `folder` up to run time t (a resume's own, or a shared past's): the rows,
/// fields and plug rows into d, and the time series' lines as they were written (returned, to
/// be written again unchanged).
std::vector<std::string> read_up_to(const fs::path& folder, double t, Driven& d) {
  read_files(folder / "timeseries.csv", folder / "fields.csv", t, d);
  read_plug(folder / "plug.csv", t, d);
  std::vector<std::string> lines;
  std::ifstream in(folder / "timeseries.csv");
  std::string line;
  std::getline(in, line);  // the header
  for (std::size_t k = 0; k < d.rows.size() && std::getline(in, line); ++k) lines.push_back(line);
  return lines;
}

}  // namespace

/// The schedule of a case as json (case.json "schedule", case_state.json), and back.
json schedule_json(const CaseSpec& c) {
  return json{{"t_step", c.t_step},
              {"duration", c.duration},
              {"snapshot_from", c.snapshot_from},
              {"hold_down", c.hold_down},
              {"t_drop", c.t_drop}};
}
CaseSpec with_schedule(CaseSpec c, const json& j) {
  c.t_step = j.at("t_step").get<double>();
  c.duration = j.at("duration").get<double>();
  c.snapshot_from = j.at("snapshot_from").get<double>();
  c.hold_down = j.at("hold_down").get<double>();
  // A case stored before the schedule held the drop time gets the spec's (the paper gold's
  // thin-plug rain-downs, which dropped at 0.06 s, had it added to their case.json: the gold
  // README).
  if (j.contains("t_drop")) c.t_drop = j.at("t_drop").get<double>();
  return c;
}

namespace {

/// The case timed to the bed that was packed: eps0 (the packing's), the first sample's height
/// and voidage, the PBM of the scene's closure.
CaseSpec timed_case(const Scenario& sc, const CaseSpec& spec, const scene::Scene& s, double eps0,
                    double H0, double eps_start) {
  if (!sc.timed || spec.fill_margin <= 0) return spec;
  const theory::ParticleBed bed(scene::material(s.config()), s.config().fluid.closure, eps0);
  return sc.timed(spec, bed, H0, eps_start);
}

}  // namespace

Driven drive(const Scenario& sc, const CaseSpec& spec_in, const std::string& dir,
             const CaseOptions& o, const DriveHooks& hooks) {
  const double interval =
      sc.sample_at_interval ? spec_in.sample_interval : spec_in.snapshot_interval;
  const bool keep_fields = sc.keep_fields;
  Driven d;
  d.spec = spec_in;
  if (o.rescore) {
    json old;
    std::ifstream(fs::path(dir) / "case.json") >> old;
    d.run_info = old.at("run");
    d.eps0 = d.run_info.at("eps0").get<double>();
    d.n_particles = d.run_info.at("particles").get<int>();
    d.wall_s = d.run_info.at("wall_s").get<double>();
    read_files(fs::path(dir) / "timeseries.csv", fs::path(dir) / "fields.csv", 1e300, d);
    if (keep_fields && !fs::exists(fs::path(dir) / "fields.csv")) d.stored_records = old.at("records");
    read_plug(fs::path(dir) / "plug.csv", 1e300, d);
    if (old.contains("extra") && old.at("extra").contains("U"))
      d.inlet_after_event = old.at("extra").at("U").get<double>();
    // The schedule the run had (a folder from before timed schedules: the spec's own).
    if (old.contains("schedule")) d.spec = with_schedule(spec_in, old.at("schedule"));
    // ... and its description: a case stored before its spec changed says what it ran.
    if (old.contains("doc")) d.spec.doc = old.at("doc").get<std::string>();
    return d;
  }
  scene::Scene s = build_scene(spec_in, o.closure);
  // Resume: the run's own checkpoint (CoupledRun::save_checkpoint: DEM, fluid, clocks, inlet)
  // and the case's state beside it; the packed bed from packed.ckpt, so nothing is packed
  // again. The resumed run is bitwise the uninterrupted one.
  const fs::path case_state = fs::path(dir) / "case_state.json";
  const fs::path csv_path = fs::path(dir) / "timeseries.csv", fields_path = fs::path(dir) / "fields.csv";
  json ck;
  std::vector<std::string> kept_rows;  // resume: the time series up to the checkpoint
  const bool resume = o.checkpoint_every_s > 0 && fs::exists(case_state) &&
                      fs::exists(fs::path(dir) / "checkpoint" / "run.ckpt") &&
                      fs::exists(fs::path(dir) / "packed.ckpt");
  const auto t0 = Clock::now();
  // A past shared with another case (CaseSpec::shares_past_with): its packed bed, if it was
  // packed for this scene by this build (the rest is checked once the run is built).
  const fs::path past_dir = spec_in.shares_past_with.empty()
                                ? fs::path()
                                : fs::path(dir).parent_path() / spec_in.shares_past_with / past_folder;
  json past;
  if (!resume && !past_dir.empty() && fs::exists(past_dir / past_record)) {
    std::ifstream(past_dir / past_record) >> past;
    if (past.value("packed_bed_key", "") != packed_bed_key(s)) {
      if (o.verbose)
        std::printf("[verify] %s: the past left by %s was packed for another scene or build; "
                    "running from the start\n", spec_in.name.c_str(), spec_in.shares_past_with.c_str());
      past = json();
    }
  }
  PackCacheEntry cache;  // the packed bed from the suite's cache, or stored there once packed
  if (!resume && past.is_null() && !o.pack_cache.empty()) cache = pack_cache_entry(o.pack_cache, s);
  const std::string packed_from = resume ? dir : !past.is_null() ? past_dir.string() : cache.from;
  CoupledRun run(s, o.verbose && !o.rescore, packed_from);
  if (!cache.store.empty()) run.store_packed_bed(cache.store);
  const fs::path past_tmp = fs::path(dir) / (std::string(past_folder) + ".tmp");
  if (spec_in.leaves_past && !resume) {
    fs::remove_all(past_tmp);
    fs::create_directories(past_tmp);
    run.save_packed_bed(past_tmp.string());
  }
  json shared_past;  // the run info's note of the past it started from
  const double W = s.config().box.width, D = s.config().box.depth;
  const double box_top = s.config().box.height, d_p = s.config().material.d;
  const bool periodic = s.config().box.periodic_x;
  double eps_ref = std::numeric_limits<double>::quiet_NaN();
  if (resume) {
    std::ifstream(case_state) >> ck;
    run.load_checkpoint(dir);
    d.eps0 = ck.at("eps0").get<double>();
    if (ck.contains("eps_ref")) eps_ref = ck.at("eps_ref").get<double>();
    if (ck.contains("schedule")) d.spec = with_schedule(spec_in, ck.at("schedule"));
    // Earlier rows and fields from the files, up to the checkpoint time.
    kept_rows = read_up_to(dir, run.time(), d);
    if (ck.contains("inlet_after_event")) d.inlet_after_event = ck.at("inlet_after_event").get<double>();
  } else {
    d.eps0 = run.packing().eps0;
    if (o.checkpoint_every_s > 0) run.save_packed_bed(dir);
    // The schedule timed to this bed (a resume has it from case_state.json); a later step of
    // the inlet moves with it.
    const Sample packed = run.sample();
    d.spec = timed_case(sc, spec_in, s, d.eps0, packed.bed_height, packed.eps_bed);
    if (hooks.inlet_from_bed) {  // the levels from the packed bed (a resume has them already)
      eps_ref = packed.eps_bed;
      run.set_inlet(hooks.inlet_from_bed(d.spec, eps_ref));
    } else if (d.spec.t_step != spec_in.t_step) {
      scene::Scene timed = s;
      sc.inlet(d.spec, timed);
      run.set_inlet(coupling::InletSchedule(
          timed.config().inlet.times, timed.config().inlet.velocities,
          coupling::InletSchedule::parse_profile(timed.config().inlet.profile)));
    }
  }
  const CaseSpec& spec = d.spec;
  const double fields_from = keep_fields ? spec.snapshot_from : 1e300;
  if (!past.is_null()) {
    // The past holds: the same step time, sampling and fields, and the same run up to there
    // (load_shared_past refuses what differs before it loads anything).
    std::string differs;
    if (past.at("until").get<double>() != past_until(spec))
      differs = "the step or drop at " + str(past_until(spec)) + " s here, " +
                str(past.at("until").get<double>()) + " s there";
    else if (past.at("sample_interval").get<double>() != interval) differs = "the sampling interval";
    else if (past.at("fields_from").get<double>() != fields_from) differs = "the voidage fields kept";
    else if (past.at("voidage_method").get<std::string>() != s.config().fluid.voidage_method)
      differs = "the voidage method";
    if (differs.empty()) {
      try {
        run.load_shared_past(past_dir.string());
      } catch (const std::invalid_argument& e) {
        differs = e.what();
      }
    }
    if (!differs.empty()) {
      if (o.verbose)
        std::printf("[verify] %s: not starting from the past of %s (%s); running from the start\n",
                    spec.name.c_str(), spec.shares_past_with.c_str(), differs.c_str());
    } else {
      kept_rows = read_up_to(past_dir, run.time(), d);
      shared_past = {{"case", spec.shares_past_with}, {"t", run.time()},
                     {"dem_steps", run.summary().dem_steps}};
      if (o.verbose)
        std::printf("[verify] %s: starts from the past of %s at t = %.4f s (the run up to the "
                    "step or drop is that case's)\n", spec.name.c_str(), spec.shares_past_with.c_str(), run.time());
    }
  }
  d.n_particles = static_cast<int>(run.dem().size());
  // Rewrite the files with what is kept, then append.
  std::ofstream csv(csv_path), fcsv(fields_path);
  csv.precision(10);
  fcsv.precision(8);
  write_timeseries_header(csv);
  for (const auto& line : kept_rows) csv << line << '\n';
  auto write_field = [](std::ostream& os, const VoidageField& f) {
    os << exact(f.t) << ',' << f.nx << ',' << f.ny << ',' << exact(f.dx) << ',' << exact(f.dy);
    for (double e : f.eps) os << ',' << exact(e);
    os << '\n';
  };
  for (const auto& f : d.fields) write_field(fcsv, f);
  std::ofstream pcsv;
  auto write_plug = [&](const PlugRow& r) {
    pcsv << exact(r.t) << ',' << r.members << ',' << exact(r.volume) << ','
         << exact(r.phi_interior) << ',' << exact(r.thickness) << '\n';
  };
  if (hooks.track_plug) {
    pcsv.open(fs::path(dir) / "plug.csv");
    pcsv.precision(10);
    pcsv << "t,members,volume,phi_interior,thickness\n";
    for (const auto& r : d.plug) write_plug(r);
  }
  bool event_done = !std::isnan(d.inlet_after_event);
  const int nx = s.config().fluid.nx, ny = s.config().fluid.ny;
  const double dx = s.config().box.width / nx, dy = s.config().box.height / ny;
  auto record = [&] {
    const Sample smp = run.sample();
    const double t = run.time();
    Row r{t, smp.U_in, smp.bed_height, smp.eps_bed, smp.eps_std, smp.pressure_drop};
    r.H_top = smp.top_particles_height;
    const auto& p = run.dem().particles();
    d.rows.push_back(r);
    write_timeseries_row(csv, smp);
    if (t >= fields_from - 1e-12) {
      d.fields.push_back({nx, ny, dx, dy, t, run.voidage()});
      write_field(fcsv, d.fields.back());
    }
    if (hooks.track_plug) {
      const auto members = plug_members(p.x, p.y, p.radius, W, periodic, box_top);
      const auto st = plug_state(p.y, p.radius, members, W, D, box_top, d_p);
      d.plug.push_back({t, st.members, st.volume, st.phi_interior, st.thickness});
      write_plug(d.plug.back());
    }
    if (hooks.event && !event_done && t >= hooks.event_time - 1e-12) {
      if (hooks.track_plug) {  // the plug as it stands at the drop: its voidage field, once
        std::ofstream pf(fs::path(dir) / "plug_field.csv");
        pf.precision(8);
        write_field(pf, VoidageField{nx, ny, dx, dy, t, run.voidage()});
      }
      d.inlet_after_event = hooks.event(run, d);
      run.set_inlet(coupling::InletSchedule({0.0}, {d.inlet_after_event},
                                            coupling::InletSchedule::Profile::step));
      event_done = true;
    }
  };
  if (!resume && shared_past.is_null()) record();
  // The past this run leaves (CaseSpec::leaves_past): its state at the last sample before the
  // step, once, with the packed bed and the files up to there; renamed into place when whole.
  const double until = past_until(spec);
  bool past_left = !spec.leaves_past || until <= 0 || fs::exists(fs::path(dir) / past_folder);
  auto leave_past = [&] {
    csv.flush();
    fcsv.flush();
    if (!fs::exists(past_tmp / "packed.ckpt")) {  // resumed: the bed from this case's folder
      fs::create_directories(past_tmp);
      for (const char* f : {"packed.ckpt", "packed.json"})
        fs::copy_file(fs::path(dir) / f, past_tmp / f, fs::copy_options::overwrite_existing);
    }
    run.save_checkpoint(past_tmp.string());
    fs::copy_file(csv_path, past_tmp / "timeseries.csv", fs::copy_options::overwrite_existing);
    fs::copy_file(fields_path, past_tmp / "fields.csv", fs::copy_options::overwrite_existing);
    if (pcsv.is_open()) {
      pcsv.flush();
      fs::copy_file(fs::path(dir) / "plug.csv", past_tmp / "plug.csv", fs::copy_options::overwrite_existing);
    }
    std::ofstream(past_tmp / past_record)
        << json{{"case", spec.name}, {"t", run.time()}, {"until", until},
                {"sample_interval", interval}, {"fields_from", fields_from},
                {"voidage_method", s.config().fluid.voidage_method},
                {"packed_bed_key", packed_bed_key(s)}, {"commit", fluidbed::solver::commit()}}
               .dump(2);
    fs::remove_all(fs::path(dir) / past_folder);
    fs::rename(past_tmp, fs::path(dir) / past_folder);
    past_left = true;
  };
  const auto t_run = Clock::now();
  auto last_ck = Clock::now(), last_progress = Clock::now();
  const double t_start = run.time();
  const int n_steps = static_cast<int>(std::llround(spec.duration / interval));
  int k = static_cast<int>(std::llround((run.time()) / interval));
  for (++k; k <= n_steps; ++k) {
    run.advance_to(k * interval);
    record();
    if (!past_left && (k + 1) * interval >= until - 1e-12 && run.time() < until - 1e-12)
      leave_past();
    if (hooks.done && hooks.done(d)) break;
    const auto now = Clock::now();
    const double t = run.time();
    if (o.verbose && std::chrono::duration<double>(now - last_progress).count() > 30) {
      const double wall = std::chrono::duration<double>(now - t_run).count();
      const double speed = (t - t_start) / std::max(wall, 1e-9);
      std::printf("[progress] %s: t = %.4f / %.4f s, %.3g s simulated per wall s, %.0f s left\n",
                  spec.name.c_str(), t, spec.duration, speed, (spec.duration - t) / std::max(speed, 1e-30));
      std::fflush(stdout);
      last_progress = now;
    }
    const bool interrupt = o.stop_at >= 0 && t >= o.stop_at - 1e-12;
    if (interrupt || (o.checkpoint_every_s > 0 &&
                      std::chrono::duration<double>(now - last_ck).count() > o.checkpoint_every_s)) {
      csv.flush();
      fcsv.flush();
      if (pcsv.is_open()) pcsv.flush();
      run.save_checkpoint(dir);
      json ckj{{"t", t}, {"eps0", d.eps0}, {"schedule", schedule_json(spec)}};
      if (event_done) ckj["inlet_after_event"] = d.inlet_after_event;
      if (std::isfinite(eps_ref)) ckj["eps_ref"] = eps_ref;
      std::ofstream(case_state) << ckj.dump(2);
      last_ck = now;
    }
    if (interrupt)
      throw CaseInterrupted(spec.name + ": stopped at t = " + str(t) +
                            " s after its checkpoint (CaseOptions::stop_at)");
  }
  d.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto& sum = run.summary();
  d.run_info = json{{"scene", sum.scene},
                    {"commit", fluidbed::solver::commit()},
                    {"dt", sum.dt_dem},
                    {"dt_cfd", sum.dt_cfd},
                    {"coupling_interval", sum.coupling_interval},
                    {"voidage_method", s.config().fluid.voidage_method},
                    {"mode", s.config().particles.mode},
                    {"closure", s.config().fluid.closure},
                    {"particles", d.n_particles},
                    {"grid", {nx, ny}},
                    {"box", {s.config().box.width, s.config().box.height, s.config().box.depth}},
                    {"periodic_x", s.config().box.periodic_x},
                    {"E", s.config().particles.E},
                    {"eps0", d.eps0},
                    {"packing_converged", run.packing().converged},
                    {"packed_bed_from_cache", !cache.from.empty()},
                    {"simulated_s", run.time()},
                    {"coupling_interval_min", sum.coupling_interval_min},
                    {"coupling_interval_max", sum.coupling_interval_max},
                    {"wall_s", d.wall_s},
                    {"resumed_from", resume ? json(ck.at("t")) : json(nullptr)},
                    {"max_mass_balance", sum.max_mass_balance},
                    {"max_momentum_balance", sum.max_momentum_balance},
                    // DEM steps taken after packing (a resumed run's included) x particles
                    {"particle_steps", double(sum.dem_steps) * d.n_particles},
                    {"min_relaxation_time", std::isfinite(sum.min_relaxation_time)
                                                ? json(sum.min_relaxation_time) : json(nullptr)},
                    {"overrides", spec.sets}};
  if (!spec.case_sets.empty()) d.run_info["case_overrides"] = spec.case_sets;
  if (resume) d.run_info["note"] = "resumed from the run's checkpoint (bitwise the uninterrupted run)";
  if (!shared_past.is_null()) d.run_info["shared_past"] = shared_past;
  return d;
}

}  // namespace fluidbed::verification::detail
