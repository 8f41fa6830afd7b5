// The verification suites. Each case below is one coupled run; the comment above it says what
// it checks, against which reference, with which tolerance and why (README.md repeats this).
#include "fluidbed/theory/format.hpp"
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#ifndef FLUIDBED_COMMIT
#define FLUIDBED_COMMIT "unknown"
#endif

namespace fluidbed::verification {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace detail {

std::string str(double x) { return theory::format_number(x); }

// Quick water cases: E = 1e7 Pa and dt = 5e-6 s. With the paper's E = 1e8 Pa the settled
// glass bed is unstable above dt ~ 3e-6 s (multi-contact vibration; the solver refuses it).
// Contacts do not set the fluidized equilibrium (drag balances the buoyant weight), which is
// what every water record scores; the paper itself used "lower than realistic contact
// parameters" for this reason.
extern const std::vector<std::string> soft_water{"particles.E=1e7", "dem.E_wall=1e7", "dem.dt=5e-6"};
// Short fall, slow start: packing time grows with the fall height.
extern const std::vector<std::string> short_fall{"packing.lattice_fill=0.5", "packing.random_speed=0.01"};

std::vector<std::string> cat(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> v;
  for (const auto& p : parts) v.insert(v.end(), p.begin(), p.end());
  return v;
}

json make_record(const CaseSpec& spec, const std::string& scenario, const std::string& quantity,
                 const std::string& unit, const Score& s, std::optional<double> paper,
                 const std::string& reason, double wall_s, json details) {
  return json{{"name", spec.name + "/" + quantity},
              {"case", spec.name},
              {"scenario", scenario},
              {"quantity", quantity},
              {"unit", unit},
              {"measured", s.measured},
              {"theory", s.theory},
              {"paper", paper ? json(*paper) : json(nullptr)},
              {"error", s.error},
              {"error_kind", s.relative ? "relative" : "absolute"},
              {"tolerance", s.tolerance},
              {"tolerance_reason", reason},
              {"pass", s.pass},
              {"wall_s", wall_s},
              {"details", std::move(details)}};
}

scene::Scene build_scene(const CaseSpec& spec, const std::string& closure) {
  scene::Scene s = scene::Scene::named(spec.scene);
  for (const auto& a : spec.sets) s.set(a);
  if (!closure.empty()) s.set("fluid.closure=" + closure);
  s.set("run.duration=" + str(spec.duration));
  switch (spec.kind) {
    case Kind::column:
      if (spec.u2 > 0) {
        s.set("inlet.times=0," + str(spec.t_step));
        s.set("inlet.velocities=" + str(spec.u1) + "," + str(spec.u2));
      } else {
        s.set("inlet.times=0");
        s.set("inlet.velocities=" + str(spec.u1));
      }
      break;
    case Kind::regime:
    case Kind::rain_down:
    case Kind::extreme:
      // A rain-down (and an extreme case with U_pack) packs the bed first, then drops to U.
      if (spec.kind == Kind::rain_down || spec.U_pack > 0) {
        s.set("inlet.times=0," + str(spec.t_drop));
        s.set("inlet.velocities=" + str(spec.U_pack) + "," + str(spec.U));
      } else {
        s.set("inlet.times=0");
        s.set("inlet.velocities=" + str(spec.U));
      }
      break;
  }
  return s;
}


// The quick suite's three case geometries, shared with the trade study (studies.cpp).

CaseSpec glass_column_case() {
  CaseSpec c;
  c.kind = Kind::column;
  c.scene = "water-glass";
  c.sets = cat({soft_water, short_fall,
                {"particles.count=600", "dem.box_width=2e-3", "dem.box_height=0.03",
                 "fluid.nx=1", "fluid.ny=60", "box.periodic_x=true"}});
  c.doc = "1D glass-water column: Eq. (7) from packed and from steady, steady voidage";
  c.u1 = 1.2e-3;
  c.u2 = 1.5e-3;
  c.t_step = 5.0;
  c.duration = 10.0;
  c.steady_window = 1.0;
  c.sample_interval = 0.02;
  return c;
}

CaseSpec alumina_2d_case(double U) {
  CaseSpec c;
  c.kind = Kind::regime;
  c.scene = "alumina-air";
  c.sets = cat({short_fall, {"particles.count=1200", "dem.box_width=1.5e-3",
                             "dem.box_height=0.01", "fluid.nx=10", "fluid.ny=40"}});
  c.doc = "2D alumina-air bed: regime vs the PBM's u_mb";
  c.U = U;
  c.duration = 0.25;
  c.snapshot_from = 0.1;
  c.snapshot_interval = 2e-3;
  c.sample_interval = 2e-3;
  return c;
}

CaseSpec rain_down_case(double U) {
  CaseSpec c;
  c.kind = Kind::rain_down;
  c.scene = "alumina-air";
  c.sets = cat({short_fall, {"particles.count=300", "dem.box_width=7e-4",
                             "dem.box_height=0.006", "fluid.nx=1", "fluid.ny=30",
                             "box.periodic_x=true"}});
  c.doc = "1D alumina plug against the top grid: dynamic-shock (rain-down) speed";
  c.U_pack = 0.2;
  c.t_drop = 0.06;
  c.U = U;
  c.duration = 0.36;
  c.sample_interval = 1e-3;
  c.snapshot_interval = 1e-3;
  return c;
}

}  // namespace detail

namespace {

using namespace detail;


// ------------------------------------------------------------------------------ quick suite

// Measured (commit 1b8dd7b, coupling interval 641 from the fluid's explicit limit; 747 before:
// 9.5, 6.6, 3.1 mm/s): the 1D plug erodes from below at 10.0, 6.7 and 1.7 mm/s at 4.2, 5
// and 6 mm/s and stays held at 7 mm/s; Eq. (8) gives u_D = 34.7 mm/s at the plug's voidage.
const char* rain_down_expected_fail =
    "physical: in the 1D DEM-CFD column every layer of a plug at eps_plug carries a drag above "
    "its weight once U > u_mf(eps_plug) = 3.5 mm/s, so nothing pulls the plug down; it only "
    "erodes at its lower edge (2-10 mm/s, slower as U rises, not at all at 7 mm/s), far below "
    "the dynamic wave speed u_D ~ 35 mm/s of Eq. (8) that the paper measured";

std::vector<CaseSpec> quick_cases() {
  std::vector<CaseSpec> v;
  {
    // glass-column: 600 glass spheres in a periodic 1D water column 2 mm (10 d) wide, 3 cm
    // high, 60 cells. Fluidized from packed at u1 = 1.2 mm/s (Eq. 7 from the packed bed,
    // u1 = u_mf(eps0 measured)), steady at 1.2 mm/s over [4, 5] s (eps vs eps_eq), stepped to
    // u2 = 1.5 mm/s at 5 s (Eq. 7 from steady, Fig. 2: u1 = U_eq(measured eps)), final voidage
    // over [9, 10] s vs eps_eq(1.5 mm/s).
    CaseSpec c = glass_column_case();
    c.name = "glass-column";
    // Measured with the DEM of cd9ffee: from packed 0.622 vs 0.623 mm/s (-0.2 %; top particles
    // 0.645, +3.5 %): pass. With the DEM of 697138c it was 0.663 (+6.3 %): a single column
    // realisation scatters by ~5 % here (u_mf is steep in eps0), so this record sits near its
    // tolerance; a seed ensemble would settle it. From steady 0.220 vs 0.278 mm/s (-21 %; top
    // particles 0.311, +12 %; 697138c: -12 % / +23 %): an expected fail. Voidages pass.
    c.expected = {
        {"surface-speed-from-steady", false,
         "measured -21 % (0.220 vs 0.278 mm/s) on bed_height, +12 % (0.311) on the top "
         "particles: the two surface measures bracket Eq. (7). The fitted rise is ~0.3 mm, half "
         "a cell of the 1D column, and the 1.2 mm/s bed is not uniform (cell std ~0.05): the "
         "paper's small step (u2 - u1 ~ 0.25 mm/s) is below what this column resolves to 5 %"}};
    v.push_back(c);
  }
  {
    // glass-2d: 700 glass spheres in a 3.6 mm x 2.4 cm water bed with side walls, 6 x 40 cells
    // (cells 0.6 mm, ~8 particles each at eps0), at the paper's top velocity 4.0 mm/s. The PBM
    // is stable for glass in water (u_K/u_D <= 0.28): the bed must stay homogeneous (no rising
    // bubbles over 1 s of snapshots); its steady voidage is scored against eps_eq(4 mm/s).
    CaseSpec c;
    c.name = "glass-2d-4.0";
    c.kind = Kind::regime;
    c.scene = "water-glass";
    c.sets = cat({soft_water, short_fall,
                  {"particles.count=700", "dem.box_width=3.6e-3", "dem.box_height=0.024",
                   "fluid.nx=6", "fluid.ny=40"}});
    c.doc = "2D glass-water bed at 4.0 mm/s: homogeneous, steady voidage";
    c.U = 4.0e-3;
    c.duration = 7.0;  // the bed is still rising at 0.25 mm/s at 4 s
    c.snapshot_from = 6.0;
    c.snapshot_interval = 0.02;
    c.sample_interval = 0.02;
    v.push_back(c);
  }
  // alumina-2d: 1200 alumina particles in a 1.5 mm x 1 cm air bed, 10 x 40 cells, paper dt.
  // At 5.0 mm/s (below the Di Felice PBM u_mb = 8.06 mm/s) homogeneous; at 12 mm/s (above)
  // bubbling: bubbles = connected cells with eps > min(eps_mean + 0.15, 0.8), >= 2 cells,
  // tracked over snapshots every 2 ms, rising >= 1 cell over >= 3 snapshots; >= 2 such tracks.
  for (double U : {5.0e-3, 12.0e-3}) {
    CaseSpec c = alumina_2d_case(U);
    c.name = U < 1e-2 ? "alumina-2d-5.0" : "alumina-2d-12.0";
    v.push_back(c);
  }
  // rain-down: 300 alumina particles in a periodic 1D air column 0.7 mm (10 d) wide, 6 mm high,
  // 30 cells. 0.2 m/s (above u_t = 0.127 m/s) for 0.06 s packs the bed against the top grid;
  // then the velocity drops to U between u_mf and 2 u_mf and the plug's lower edge is tracked.
  for (double U : {4.2e-3, 5.0e-3, 6.0e-3, 7.0e-3}) {
    CaseSpec c = rain_down_case(U);
    c.name = "rain-down-" + str(U * 1e3);
    for (const char* q : {"interface-speed-tracked", "interface-speed-paper"})
      c.expected.push_back({q, false, rain_down_expected_fail});
    v.push_back(c);
  }
  return v;
}

// ------------------------------------------------------------------------------ paper suite

std::vector<CaseSpec> paper_cases() {
  std::vector<CaseSpec> v;
  // Water (Table 1, 15000 particles, 36 x 100 cells, E = 1e8 Pa): dt = 2.5e-6 s, below the
  // multi-contact limit ~3e-6 s of the settled bed (the paper's 1e-5 s is refused).
  // Each velocity: fluidized from packed (Eq. 7), steady over the last 5 s of 30 s, regime.
  for (double U : {0.9e-3, 1.2e-3, 1.5e-3, 4.0e-3}) {
    CaseSpec c;
    c.name = "paper-water-" + str(U * 1e3);
    c.kind = Kind::regime;
    c.scene = "water-glass";
    c.sets = cat({short_fall, {"dem.dt=2.5e-6"}});
    c.doc = "Table 1 bed at " + str(U * 1e3) + " mm/s: steady voidage (Fig. 1), homogeneous";
    c.U = U;
    c.duration = 30.0;
    c.snapshot_from = 25.0;
    c.snapshot_interval = 0.05;
    c.sample_interval = 0.05;
    v.push_back(c);
  }
  // Fig. 2: steady at 1.2 mm/s (30 s), then 0.9 and 1.5 mm/s.
  for (double u2 : {0.9e-3, 1.5e-3}) {
    CaseSpec c;
    c.name = "paper-water-step-1.2-" + str(u2 * 1e3);
    c.kind = Kind::column;
    c.scene = "water-glass";
    c.sets = cat({short_fall, {"dem.dt=2.5e-6"}});
    c.doc = "Fig. 2: step 1.2 -> " + str(u2 * 1e3) + " mm/s from steady";
    c.u1 = 1.2e-3;
    c.u2 = u2;
    c.t_step = 30.0;
    c.duration = 60.0;
    c.steady_window = 5.0;
    c.sample_interval = 0.05;
    v.push_back(c);
  }
  // Air (Table 2, 10000 particles, 25 x 100 cells, dt = 5e-7 s): Fig. 3 and the regime.
  for (double U : {4.5e-3, 5.0e-3, 5.5e-3, 6.0e-3, 6.5e-3, 7.0e-3, 9.0e-3, 12.0e-3}) {
    CaseSpec c;
    c.name = "paper-air-" + str(U * 1e3);
    c.kind = Kind::regime;
    c.scene = "alumina-air";
    c.sets = short_fall;
    c.doc = "Table 2 bed at " + str(U * 1e3) + " mm/s: steady voidage (Fig. 3), regime";
    c.U = U;
    c.duration = 2.0;
    c.snapshot_from = 1.0;
    c.snapshot_interval = 2e-3;
    c.sample_interval = 2e-3;
    v.push_back(c);
  }
  // Fig. 5: rain-down of the Table 2 bed, velocities between u_mf and 2 u_mf.
  for (double U : {4.0e-3, 4.5e-3, 5.0e-3, 6.0e-3, 7.0e-3}) {
    CaseSpec c;
    c.name = "paper-rain-down-" + str(U * 1e3);
    c.kind = Kind::rain_down;
    c.scene = "alumina-air";
    c.sets = short_fall;
    c.doc = "Fig. 5: rain-down at " + str(U * 1e3) + " mm/s";
    c.U_pack = 0.2;
    c.t_drop = 0.15;
    c.U = U;
    c.duration = 1.0;
    c.sample_interval = 1e-3;
    c.snapshot_interval = 1e-3;
    v.push_back(c);
  }
  return v;
}

// ------------------------------------------------------------------------------ records


struct Row {
  double t, U_in, H, eps_bed, eps_std, dp;
  double H_top = 0;  ///< mean top (y + R) of the highest W/d particles: a second surface measure
};


/// Shifts a step schedule so that absolute time t0 becomes 0 (resume).
void shift_schedule(scene::Scene& s, double t0) {
  const auto times = s.numbers("inlet.times");
  const auto vel = s.numbers("inlet.velocities");
  std::string ts = "0", vs;
  double v0 = vel.front();
  for (std::size_t i = 0; i < times.size(); ++i)
    if (times[i] <= t0) v0 = vel[i];
  vs = str(v0);
  for (std::size_t i = 0; i < times.size(); ++i)
    if (times[i] > t0) {
      ts += "," + str(times[i] - t0);
      vs += "," + str(vel[i]);
    }
  s.set("inlet.times=" + ts);
  s.set("inlet.velocities=" + vs);
}

using Clock = std::chrono::steady_clock;

/// Drives one run: samples every `interval`, voidage fields from `fields_from`, checkpoints,
/// progress, and resume from dir/checkpoint.* (see README: what resumes).
struct Driven {
  std::vector<Row> rows;
  std::vector<VoidageField> fields;
  double eps0 = 0;
  int n_particles = 0;
  double wall_s = 0;
  json run_info;
};

void read_files(const fs::path& csv_path, const fs::path& fields_path, double t_max, Driven& d) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    Row r{};
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &r.t, &r.U_in, &r.H,
                    &r.eps_bed, &r.eps_std, &r.dp, &r.H_top) >= 6 && r.t <= t_max + 1e-12)
      d.rows.push_back(r);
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

Driven drive(const CaseSpec& spec, const std::string& dir, const CaseOptions& o, double interval,
             double fields_from) {
  Driven d;
  if (o.rescore) {
    json old;
    std::ifstream(fs::path(dir) / "case.json") >> old;
    d.run_info = old.at("run");
    d.eps0 = d.run_info.at("eps0").get<double>();
    d.n_particles = d.run_info.at("particles").get<int>();
    d.wall_s = d.run_info.at("wall_s").get<double>();
    read_files(fs::path(dir) / "timeseries.csv", fs::path(dir) / "fields.csv", 1e300, d);
    return d;
  }
  scene::Scene s = build_scene(spec, o.closure);
  const fs::path ck_json = fs::path(dir) / "checkpoint.json", ck_bin = fs::path(dir) / "checkpoint.bin";
  const fs::path csv_path = fs::path(dir) / "timeseries.csv", fields_path = fs::path(dir) / "fields.csv";
  double offset = 0;
  json ck;
  const bool resume = o.checkpoint_every_s > 0 && fs::exists(ck_json) && fs::exists(ck_bin);
  if (resume) {
    std::ifstream(ck_json) >> ck;
    offset = ck.at("t").get<double>();
    shift_schedule(s, offset);
    s.set("coupling.interval=" + std::to_string(ck.at("coupling_interval").get<int>()));
    s.set("packing.max_time=1e-4");  // the particles come from the checkpoint
  }
  const auto t0 = Clock::now();
  CoupledRun run(s, o.verbose && !o.rescore);
  const double W = s.number("dem.box_width"), D = s.number("dem.box_depth");
  (void)W;
  (void)D;
  if (resume) {
    run.dem().load_checkpoint(ck_bin.string());
    d.eps0 = ck.at("eps0").get<double>();
    // The fluid restarts from hydrostatic: relax it for 3 fluid steps with the particles held
    // (scene_ is the run's own copy; particles.frozen is read at every interval).
    auto& own = const_cast<scene::Scene&>(run.scene());
    own.set("particles.frozen=true");
    run.advance_to(3.5 * run.dt_cfd());
    own.set("particles.frozen=false");
    offset -= run.time();
    // Earlier rows and fields from the files, up to the checkpoint time.
    read_files(csv_path, fields_path, ck.at("t").get<double>(), d);
  } else {
    d.eps0 = run.packing().eps0;
  }
  d.n_particles = static_cast<int>(run.dem().size());
  // Rewrite the files with what is kept, then append.
  std::ofstream csv(csv_path), fcsv(fields_path);
  csv.precision(10);
  fcsv.precision(8);
  csv << "t,U_in,bed_height,eps_bed,eps_std,pressure_drop,top_particles_height\n";
  auto write_row = [&](const Row& r) {
    csv << r.t << ',' << r.U_in << ',' << r.H << ',' << r.eps_bed << ',' << r.eps_std << ','
        << r.dp << ',' << r.H_top << '\n';
  };
  for (const auto& r : d.rows) write_row(r);
  auto write_field = [&](const VoidageField& f) {
    fcsv << f.t << ',' << f.nx << ',' << f.ny << ',' << f.dx << ',' << f.dy;
    for (double e : f.eps) fcsv << ',' << e;
    fcsv << '\n';
  };
  for (const auto& f : d.fields) write_field(f);
  const int nx = s.integer("fluid.nx"), ny = s.integer("fluid.ny");
  const double dx = s.number("dem.box_width") / nx, dy = s.number("dem.box_height") / ny;
  std::vector<double> top;
  const std::size_t n_top = static_cast<std::size_t>(
      std::max(1.0, std::round(s.number("dem.box_width") / s.number("material.d"))));
  auto record = [&] {
    const Sample smp = run.sample();
    const double t = offset + run.time();
    Row r{t, smp.U_in, smp.bed_height, smp.eps_bed, smp.eps_std, smp.pressure_drop};
    const auto& p = run.dem().particles();
    top.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) top[i] = p.y[i] + p.radius[i];
    const std::size_t m = std::min(top.size(), n_top);
    std::nth_element(top.begin(), top.begin() + static_cast<std::ptrdiff_t>(m - 1), top.end(),
                     std::greater<double>());
    for (std::size_t i = 0; i < m; ++i) r.H_top += top[i] / double(m);
    d.rows.push_back(r);
    write_row(r);
    if (t >= fields_from - 1e-12) {
      d.fields.push_back({nx, ny, dx, dy, t, run.voidage()});
      write_field(d.fields.back());
    }
  };
  if (!resume) record();
  const auto t_run = Clock::now();
  auto last_ck = Clock::now(), last_progress = Clock::now();
  const double t_start = offset + run.time();
  const int n_steps = static_cast<int>(std::llround(spec.duration / interval));
  int k = static_cast<int>(std::llround((offset + run.time()) / interval));
  for (++k; k <= n_steps; ++k) {
    run.advance_to(k * interval - offset);
    record();
    const auto now = Clock::now();
    const double t = offset + run.time();
    if (o.verbose && std::chrono::duration<double>(now - last_progress).count() > 30) {
      const double wall = std::chrono::duration<double>(now - t_run).count();
      const double speed = (t - t_start) / std::max(wall, 1e-9);
      std::printf("[progress] %s: t = %.4f / %.4f s, %.3g s simulated per wall s, %.0f s left\n",
                  spec.name.c_str(), t, spec.duration, speed, (spec.duration - t) / std::max(speed, 1e-30));
      std::fflush(stdout);
      last_progress = now;
    }
    if (o.checkpoint_every_s > 0 &&
        std::chrono::duration<double>(now - last_ck).count() > o.checkpoint_every_s) {
      csv.flush();
      fcsv.flush();
      run.dem().save_checkpoint(ck_bin.string());
      std::ofstream(ck_json) << json{{"t", t}, {"eps0", d.eps0},
                                     {"coupling_interval", run.coupling_interval()}}.dump(2);
      last_ck = now;
    }
  }
  d.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto& sum = run.summary();
  d.run_info = json{{"scene", sum.scene},
                    {"commit", FLUIDBED_COMMIT},
                    {"dt", sum.dt_dem},
                    {"dt_cfd", sum.dt_cfd},
                    {"coupling_interval", sum.coupling_interval},
                    {"voidage_method", s.text("fluid.voidage_method")},
                    {"mode", s.text("particles.mode")},
                    {"closure", s.text("fluid.closure")},
                    {"particles", d.n_particles},
                    {"grid", {nx, ny}},
                    {"box", {s.number("dem.box_width"), s.number("dem.box_height"), s.number("dem.box_depth")}},
                    {"periodic_x", s.flag("box.periodic_x")},
                    {"E", s.number("particles.E")},
                    {"eps0", d.eps0},
                    {"packing_converged", run.packing().converged},
                    {"simulated_s", spec.duration},
                    {"wall_s", d.wall_s},
                    {"resumed_from", resume ? json(ck.at("t")) : json(nullptr)},
                    {"max_mass_balance", sum.max_mass_balance},
                    {"max_momentum_balance", sum.max_momentum_balance},
                    // DEM steps taken after packing (since the resume, if resumed) x particles
                    {"particle_steps", double(sum.dem_steps) * d.n_particles},
                    {"min_relaxation_time", std::isfinite(sum.min_relaxation_time)
                                                ? json(sum.min_relaxation_time) : json(nullptr)},
                    {"overrides", spec.sets}};
  if (resume) d.run_info["note"] = "resumed: particles from the DEM checkpoint, fluid re-initialised";
  return d;
}

template <class F>
std::vector<double> column(const std::vector<Row>& rows, F f) {
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(f(r));
  return v;
}

// ------------------------------------------------------------------------------ analyses

const char* slope_reason =
    "5 % on the Eq. (7) slope: in a periodic 1D column the rise is one-dimensional, as Eq. (7) "
    "assumes; the window (step to 40 % of the predicted change) keeps to the linear part; "
    "the 5 % covers the noise of the surface measure (~1/10 of a cell) over that window";
const char* voidage_reason =
    "2 % relative on the steady voidage: the PBM equilibrium is exact for a uniform suspension; "
    "the column's finite-cell voidage and wall-free periodic box leave ~1 % deviations";
const char* water_contacts =
    "; water cases run at E = 1e7 Pa, dt = 5e-6 s (the paper's E = 1e8 Pa is unstable above "
    "dt ~ 3e-6 s); contacts do not set the fluidized equilibrium, which is what is scored";

json analyse_column(const CaseSpec& spec, const Driven& d, const theory::ParticleBed& bed,
                    const std::string& extra_reason) {
  json recs = json::array();
  const auto t = column(d.rows, [](const Row& r) { return r.t; });
  const auto H = column(d.rows, [](const Row& r) { return r.H; });
  const auto eb = column(d.rows, [](const Row& r) { return r.eps_bed; });
  const auto es = column(d.rows, [](const Row& r) { return r.eps_std; });
  const auto Ht = column(d.rows, [](const Row& r) { return r.H_top; });
  SlopeWindowOptions wo;
  wo.fraction = spec.slope_fraction;
  const double w = d.wall_s;
  // The same window fitted on the top particles' height: a second, grid-free surface measure.
  auto top_slope = [&](const SurfaceSlope& sl) {
    std::vector<double> tt, hh;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= sl.t_begin && t[i] <= sl.t_end) {
        tt.push_back(t[i]);
        hh.push_back(Ht[i]);
      }
    return tt.size() >= 2 ? fit_line(tt, hh).slope : 0.0;
  };
  // 1. From packed: u1 = U_eq(eps0 measured) = u_mf(eps0).
  {
    const double eps_start = eb.front();
    const double eps2 = bed.eps_eq(spec.u1);
    const double dH = H.front() * ((1 - eps_start) / (1 - eps2) - 1);
    const auto sl = surface_slope(t, H, 0.0, dH, wo);
    const double theory = theory::ParticleBed::surface_speed(bed.u_mf(), spec.u1);
    recs.push_back(make_record(
        spec, "step-change", "surface-speed-from-packed", "m/s",
        score_relative(sl.fit.slope, theory, spec.slope_tolerance), std::nullopt,
        std::string(slope_reason) + extra_reason, w,
        {{"u1", bed.u_mf()}, {"u2", spec.u1}, {"eps0", d.eps0}, {"eps_eq_u2", eps2},
         {"window", {sl.t_begin, sl.t_end}}, {"points", sl.fit.n}, {"r2", sl.fit.r2},
         {"slope_stderr", sl.fit.slope_stderr}, {"predicted_dH", dH}, {"reached", sl.reached},
         {"slope_top_particles", top_slope(sl)}}));
  }
  if (spec.u2 <= 0) return recs;
  // 2. Steady at u1 over [t_step - window, t_step].
  const auto st = steady_stats(t, eb, es, H, spec.t_step - spec.steady_window, spec.t_step);
  {
    const double th = bed.eps_eq(spec.u1);
    recs.push_back(make_record(
        spec, "steady-expansion", "steady-voidage-u1", "-",
        score_relative(st.eps_mean, th, spec.voidage_tolerance), std::nullopt,
        std::string(voidage_reason) + extra_reason, w,
        {{"U", spec.u1}, {"window", {spec.t_step - spec.steady_window, spec.t_step}},
         {"eps_time_std", st.eps_time_std}, {"eps_space_std", st.eps_space_std},
         {"H_drift", st.H_drift}, {"samples", st.n}}));
  }
  // 3. Step u1 -> u2 from the steady state: u1 = U_eq(measured eps).
  {
    const double u1m = bed.U_eq(st.eps_mean);
    const double eps2 = bed.eps_eq(spec.u2);
    double H0 = 0;
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= spec.t_step - spec.steady_window && t[i] <= spec.t_step) {
        H0 += H[i];
        ++n;
      }
    H0 /= std::max(n, 1);
    const double dH = H0 * ((1 - st.eps_mean) / (1 - eps2) - 1);
    const auto sl = surface_slope(t, H, spec.t_step, dH, wo);
    const double theory = theory::ParticleBed::surface_speed(u1m, spec.u2);
    recs.push_back(make_record(
        spec, "step-change", "surface-speed-from-steady", "m/s",
        score_relative(sl.fit.slope, theory, spec.slope_tolerance), std::nullopt,
        std::string(slope_reason) + extra_reason, w,
        {{"u1_inlet", spec.u1}, {"u1_from_measured_eps", u1m}, {"eps1", st.eps_mean},
         {"u2", spec.u2}, {"eps_eq_u2", eps2}, {"window", {sl.t_begin, sl.t_end}},
         {"points", sl.fit.n}, {"r2", sl.fit.r2}, {"slope_stderr", sl.fit.slope_stderr},
         {"predicted_dH", dH}, {"reached", sl.reached}, {"slope_top_particles", top_slope(sl)}}));
  }
  // 4. Final voidage at u2 over the last window.
  {
    const auto fs2 = steady_stats(t, eb, es, H, spec.duration - spec.steady_window, spec.duration + 1e-9);
    const double th = bed.eps_eq(spec.u2);
    recs.push_back(make_record(
        spec, "step-change", "final-voidage-u2", "-",
        score_relative(fs2.eps_mean, th, spec.voidage_tolerance), std::nullopt,
        std::string(voidage_reason) + extra_reason, w,
        {{"U", spec.u2}, {"window", {spec.duration - spec.steady_window, spec.duration}},
         {"eps_time_std", fs2.eps_time_std}, {"eps_space_std", fs2.eps_space_std},
         {"H_drift", fs2.H_drift}}));
  }
  return recs;
}

json analyse_regime(const CaseSpec& spec, const Driven& d, const theory::ParticleBed& bed,
                    const std::string& extra_reason) {
  json recs = json::array();
  const auto t = column(d.rows, [](const Row& r) { return r.t; });
  const auto H = column(d.rows, [](const Row& r) { return r.H; });
  const auto eb = column(d.rows, [](const Row& r) { return r.eps_bed; });
  const auto es = column(d.rows, [](const Row& r) { return r.eps_std; });
  const double w = d.wall_s;
  const auto mb = bed.minimum_bubbling();
  const bool pbm_bubbling = mb.u_mb && spec.U > *mb.u_mb;
  const auto rg = classify_regime(d.fields);
  json details{{"U", spec.U},
               {"rising_tracks", rg.rising_tracks},
               {"bubble_detections", rg.bubble_detections},
               {"snapshots", rg.snapshots},
               {"snapshots_with_bubbles", rg.snapshots_with_bubbles},
               {"eps_mean_cells", rg.eps_mean},
               {"eps_std_cells", rg.eps_std},
               {"mean_rise_speed", rg.mean_rise_speed},
               {"eps_mb", mb.eps_mb ? json(*mb.eps_mb) : json(nullptr)},
               {"u_mb", mb.u_mb ? json(*mb.u_mb) : json(nullptr)},
               {"max_uK_over_uD", mb.max_uK_over_uD},
               {"criterion", "bubbling if >= 2 tracks of >= 2-cell regions with eps > "
                             "min(eps_mean + 0.15, 0.8) inside the bed rise >= 3 cells over >= 3 "
                             "snapshots; measured/theory 1 = bubbling, 0 = homogeneous"}};
  recs.push_back(make_record(
      spec, "regime", "regime-bubbling", "-",
      score_absolute(rg.bubbling ? 1.0 : 0.0, pbm_bubbling ? 1.0 : 0.0, 0.0), std::nullopt,
      "exact: the regime must match the PBM's (homogeneous below u_mb, bubbling above; glass "
      "in water is stable at every voidage)" + extra_reason,
      w, details));
  // Steady voidage over the snapshot window (Fig. 1 / Fig. 3); the PBM eps_eq assumes a uniform
  // bed, so it is only scored where the PBM predicts homogeneous fluidization.
  const auto st = steady_stats(t, eb, es, H, spec.snapshot_from, spec.duration + 1e-9);
  const double th = bed.eps_eq(spec.U);
  std::optional<double> paper;
  if (spec.scene == "alumina-air" && std::abs(spec.U - 9.0e-3) < 1e-9) paper = 0.536;
  auto sc = score_relative(st.eps_mean, th, pbm_bubbling ? 0.05 : 0.02);
  recs.push_back(make_record(
      spec, "steady-expansion", "steady-voidage", "-", sc, paper,
      std::string(pbm_bubbling ? "5 % relative: above u_mb the bed is not uniform and eps_eq "
                                 "(a uniform-bed equilibrium) is only indicative"
                               : voidage_reason) + extra_reason,
      w,
      {{"U", spec.U}, {"window", {spec.snapshot_from, spec.duration}},
       {"eps_time_std", st.eps_time_std}, {"eps_space_std", st.eps_space_std},
       {"H_drift", st.H_drift}, {"samples", st.n}}));
  return recs;
}

json analyse_rain_down(const CaseSpec& spec, const Driven& d, const theory::ParticleBed& bed0,
                       const std::string& closure, const theory::Material& m, json& extra) {
  json recs = json::array();
  const double w = d.wall_s;
  // Packed solid fraction of the plug just before the drop: mean over the plug's rows.
  const VoidageField* before = nullptr;
  for (const auto& f : d.fields)
    if (f.t <= spec.t_drop + 1e-12) before = &f;
  if (!before) throw std::runtime_error(spec.name + ": no voidage field before the drop");
  const auto phi0 = row_solid_fraction(*before);
  const double loose = 0.7 * (1 - d.eps0);
  double sum = 0;
  int n = 0;
  for (int j = before->ny - 1; j >= 0 && phi0[std::size_t(j)] >= loose; --j) {
    sum += phi0[std::size_t(j)];
    ++n;
  }
  if (n == 0) throw std::runtime_error(spec.name + ": no plug against the top grid at the drop");
  const double phi_plug = sum / n, eps_plug = 1 - phi_plug;
  const double threshold = 0.8 * phi_plug;
  std::vector<double> t;
  std::vector<std::optional<double>> edge;
  for (const auto& f : d.fields) {
    t.push_back(f.t);
    edge.push_back(plug_lower_edge(row_solid_fraction(f), f.dy, threshold));
  }
  const double top = before->ny * before->dy;
  const auto rd = rain_down_interface(t, edge, spec.t_drop, top);
  const theory::ParticleBed bed(m, closure, eps_plug);
  const double u_mf = bed.u_mf();
  const double theory = bed.dynamic_shock_speed(spec.U);
  extra = json{{"U", spec.U}, {"u_mf_plug", u_mf}, {"eps_plug", eps_plug},
               {"u_D_plug", bed.u_D(eps_plug)}, {"speed_tracked", rd.tracked.slope},
               {"speed_paper", rd.speed_paper}, {"detached", rd.detached},
               {"H_plug0", rd.H_plug0}, {"t_detach", rd.t_detach}};
  (void)bed0;
  const char* reason =
      "15 % against dynamic_shock_speed(U): that curve is our Rankine-Hugoniot model "
      "(docs/theory.md), not the paper's, and the paper reports ~5 % scatter of the measured "
      "speed near u_mf; a plug that never detaches fails";
  recs.push_back(make_record(
      spec, "rain-down", "interface-speed-tracked", "m/s",
      score_relative(rd.points >= 3 ? rd.tracked.slope : 0.0, theory, 0.15), std::nullopt, reason,
      w,
      {{"U", spec.U}, {"excess", spec.U - u_mf}, {"eps_plug", eps_plug}, {"u_mf_plug", u_mf},
       {"threshold_phi", threshold}, {"points", rd.points}, {"r2", rd.tracked.r2},
       {"H_plug0", rd.H_plug0}, {"detached", rd.detached}}));
  recs.push_back(make_record(
      spec, "rain-down", "interface-speed-paper", "m/s",
      score_relative(rd.detached ? rd.speed_paper : 0.0, theory, 0.15), std::nullopt, reason, w,
      {{"U", spec.U}, {"excess", spec.U - u_mf}, {"H_plug0", rd.H_plug0},
       {"t_detach", rd.t_detach}, {"detached", rd.detached}}));
  return recs;
}

}  // namespace

std::vector<CaseSpec> suite_cases(const std::string& suite) {
  if (suite == "quick") return quick_cases();
  if (suite == "paper") return paper_cases();
  if (suite == "trade") return trade_cases();
  if (suite == "extremes") return extreme_cases();
  throw std::invalid_argument("suite = '" + suite + "' is unknown; allowed: quick, paper, trade, extremes");
}

json run_case(const CaseSpec& spec, const std::string& dir, const CaseOptions& o) {
  fs::create_directories(dir);
  if (spec.kind == Kind::extreme) return run_extreme_case(spec, dir, o.closure);
  const scene::Scene s = build_scene(spec, o.closure);
  const theory::Material m{s.number("material.d"), s.number("material.rho_p"),
                           s.number("material.rho_f"), s.number("material.mu")};
  const std::string closure = s.text("fluid.closure");
  const double interval = spec.kind == Kind::column ? spec.sample_interval : spec.snapshot_interval;
  const double fields_from = spec.kind == Kind::regime ? spec.snapshot_from
                             : spec.kind == Kind::rain_down ? spec.t_drop - 5 * interval
                                                            : 1e300;
  const Driven d = drive(spec, dir, o, interval, fields_from);
  const theory::ParticleBed bed(m, closure, d.eps0);
  const std::string extra_reason = spec.scene == "water-glass" && s.number("particles.E") < 1e8
                                       ? water_contacts : "";
  json out{{"case", spec.name}, {"doc", spec.doc}, {"run", d.run_info}, {"extra", json::object()}};
  json recs;
  switch (spec.kind) {
    case Kind::column: recs = analyse_column(spec, d, bed, extra_reason); break;
    case Kind::regime: recs = analyse_regime(spec, d, bed, extra_reason); break;
    case Kind::rain_down: {
      json extra;
      recs = analyse_rain_down(spec, d, bed, closure, m, extra);
      out["extra"] = extra;
      break;
    }
    case Kind::extreme: break;  // run_extreme_case above
  }
  for (auto& r : recs) r["run"] = d.run_info;
  apply_expectations(spec, recs);
  out["records"] = recs;
  std::ofstream(fs::path(dir) / "case.json") << out.dump(2) << '\n';
  return out;
}

void apply_expectations(const CaseSpec& spec, json& records) {
  for (auto& r : records) {
    if (spec.trade) {
      // The trade study turns knobs to coarse settings on purpose: its records are measured
      // and tabulated (trade_table), not expected to pass.
      r["expected"] = "info";
      r["expected_reason"] = "speed-accuracy trade run (" + spec.trade->knob + " = " +
                             spec.trade->value + "): informational";
      continue;
    }
    r["expected"] = "pass";
    r["expected_reason"] = "";
    for (const auto& e : spec.expected)
      if (e.quantity == r.at("quantity").get<std::string>()) {
        r["expected"] = e.pass ? "pass" : "fail";
        r["expected_reason"] = e.reason;
      }
  }
}

std::vector<json> aggregate_records(const std::vector<json>& cases) {
  std::vector<json> out;
  std::vector<double> ex, sp_tr, sp_pa, ex_pa;
  double uD = 0, curve_err = 0;
  int n_curve = 0;
  double wall = 0;
  json first_run;
  std::string prefix;
  for (const auto& c : cases) {
    const auto& e = c.at("extra");
    if (!e.contains("speed_tracked")) continue;
    // The trade study's rain-down runs are one velocity under different knobs, not a fit.
    if (c.at("case").get<std::string>().rfind("trade-", 0) == 0) continue;
    if (first_run.is_null()) first_run = c.at("run");
    prefix = c.at("case").get<std::string>().rfind("paper", 0) == 0 ? "paper-" : "";
    wall += c.at("run").at("wall_s").get<double>();
    const double excess = e.at("U").get<double>() - e.at("u_mf_plug").get<double>();
    if (e.at("speed_tracked").get<double>() > 0) {
      ex.push_back(excess);
      sp_tr.push_back(e.at("speed_tracked").get<double>());
    }
    if (e.at("detached").get<bool>()) {
      ex_pa.push_back(excess);
      sp_pa.push_back(e.at("speed_paper").get<double>());
    }
    uD += e.at("u_D_plug").get<double>();
    ++n_curve;
    (void)curve_err;
  }
  if (n_curve == 0) return out;
  uD /= n_curve;
  const char* reason =
      "10 % on the intercept against Eq. (8)'s u_D(eps0 of the plug): the paper's own fit gave "
      "37.7 vs 34.6 mm/s (9 %) with ~5 % scatter of the points; needs >= 3 velocities with a "
      "measured speed, else it fails";
  auto fit_record = [&](const std::string& q, const std::vector<double>& x,
                        const std::vector<double>& y) {
    CaseSpec agg;
    agg.name = prefix + "rain-down-fit";
    LinearFit f;
    if (x.size() >= 2) f = fit_line(x, y);
    Score s = score_relative(x.size() >= 3 ? f.intercept : 0.0, uD, 0.10);
    json r = make_record(agg, "rain-down", q, "m/s", s, 37.7e-3, reason, wall,
                         {{"points", x.size()}, {"excess", x}, {"speed", y}, {"slope", f.slope},
                          {"r2", f.r2}, {"paper_r2", 0.9754}, {"u_D_eq8", uD}});
    r["run"] = first_run;
    // Expected to fail with its per-velocity points (quick suite; see rain_down_expected_fail).
    r["expected"] = prefix.empty() ? "fail" : "pass";
    r["expected_reason"] = prefix.empty() ? rain_down_expected_fail : "";
    out.push_back(r);
  };
  fit_record("u_D-intercept-tracked", ex, sp_tr);
  fit_record("u_D-intercept-paper-method", ex_pa, sp_pa);
  return out;
}

}  // namespace fluidbed::verification
