// `fluidbed report DIR`: the validation report of a results folder (a `fluidbed verify` output,
// quick or paper, with optional trade/, extremes/ and bench/ beside its results.json), written
// into DIR as report.html and report-figures/*.png by reports/fluidbed_report.py. The report
// reads result files only; this subcommand just runs it with the Python that has NumPy and
// matplotlib (FLUIDBED_PYTHON, default /usr/bin/python3).
#include "subcommand.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef FLUIDBED_REPORT_SCRIPT
#define FLUIDBED_REPORT_SCRIPT "reports/fluidbed_report.py"
#endif
#ifndef FLUIDBED_PLOT_SCRIPT
#define FLUIDBED_PLOT_SCRIPT "reports/run_plots.py"
#endif
#ifndef FLUIDBED_PYTHON
#define FLUIDBED_PYTHON "/usr/bin/python3"
#endif

namespace fluidbed::app {

namespace {

struct ReportOptions {
  std::string dir;
  std::string out;
};

[[noreturn]] void exec_python(const char* what, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(FLUIDBED_PYTHON, argv.data());
  throw std::runtime_error(std::string(what) + ": cannot run " + FLUIDBED_PYTHON + ": " +
                           std::strerror(errno) + " (install python3-numpy and python3-matplotlib: ci/setup.sh)");
}

int run_plot(const ReportOptions& o) {
  namespace fs = std::filesystem;
  if (!fs::exists(fs::path(o.dir) / "timeseries.csv"))
    throw std::invalid_argument("fluidbed plot: DIR = '" + o.dir +
                                "' holds no timeseries.csv (give the --out folder of a "
                                "`fluidbed run`)");
  std::vector<std::string> args{FLUIDBED_PYTHON, FLUIDBED_PLOT_SCRIPT, o.dir};
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  exec_python("fluidbed plot", args);
}

int run_report(const ReportOptions& o) {
  namespace fs = std::filesystem;
  if (!fs::exists(fs::path(o.dir) / "results.json"))
    throw std::invalid_argument("fluidbed report: DIR = '" + o.dir +
                                "' holds no results.json (give the --out folder of a "
                                "`fluidbed verify` run)");
  if (!fs::exists(FLUIDBED_REPORT_SCRIPT))
    throw std::runtime_error(std::string("fluidbed report: the generator ") +
                             FLUIDBED_REPORT_SCRIPT + " is missing");
  std::vector<std::string> args{FLUIDBED_PYTHON, FLUIDBED_REPORT_SCRIPT, o.dir};
  if (!o.out.empty()) {
    args.push_back("--out");
    args.push_back(o.out);
  }
  exec_python("fluidbed report", args);
}

}  // namespace

Subcommand report_command() {
  return {"report", "Validation report (HTML + PNG figures) of a results folder",
          [](CLI::App& sub) -> std::function<int()> {
            auto o = std::make_shared<ReportOptions>();
            sub.add_option("DIR", o->dir, "results folder of `fluidbed verify` (results.json)")
                ->required();
            sub.add_option("--out", o->out, "write the report here instead of DIR");
            return [o] { return run_report(*o); };
          }};
}

Subcommand plot_command() {
  return {"plot", "Figures of a run folder: bed height, voidage and pressure drop / bed weight "
                  "over time, the last voidage field (DIR/plots/*.png)",
          [](CLI::App& sub) -> std::function<int()> {
            auto o = std::make_shared<ReportOptions>();
            sub.add_option("DIR", o->dir, "output folder of `fluidbed run --out`")->required();
            sub.add_option("--out", o->out, "write the PNGs here instead of DIR/plots");
            return [o] { return run_plot(*o); };
          }};
}

}  // namespace fluidbed::app
