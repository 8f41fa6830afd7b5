// fluidbed: the command-line entry point. Subcommands come from the registry in subcommands.cpp.
#include "subcommand.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "fluidbed/solver/version.hpp"

#include <exception>
#include <iostream>
#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace {

/// Levenshtein distance, for "did you mean" on a misspelt subcommand.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

int main(int argc, char** argv) {
  // OpenMP threads wait passively (the runtime reads the policy at load: re-executes once).
  fluidbed::parallel::ensure_passive_wait(argv);
  CLI::App app{"fluidbed: DEM-CFD fluidized beds scored against the Particle Bed Model"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("fluidbed ") + fluidbed::solver::version() +
                                        " (commit " + fluidbed::solver::commit() + ")");
  std::map<std::string, std::function<int()>> actions;
  for (const auto& cmd : fluidbed::app::subcommands()) {
    CLI::App* sub = app.add_subcommand(std::string(cmd.name), std::string(cmd.help));
    actions[std::string(cmd.name)] = cmd.setup(*sub);
  }
  // A first word that is no subcommand: name the closest one (CLI11 would only say that a
  // subcommand is required).
  if (argc >= 2 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string best;
    std::size_t best_d = std::string::npos;
    std::string names;
    for (const auto& cmd : fluidbed::app::subcommands()) {
      const std::string name(cmd.name);
      names += (names.empty() ? "" : ", ") + name;
      if (name == word) {
        best_d = 0;
        break;
      }
      const std::size_t dist = edit_distance(word, name);
      if (dist < best_d) best_d = dist, best = name;
    }
    if (best_d != 0) {
      std::cerr << "fluidbed: error: '" << word << "' is not a subcommand";
      if (best_d <= 2) std::cerr << "; did you mean '" << best << "'?";
      std::cerr << " (subcommands: " << names << ")\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const auto& [name, action] : actions)
      if (app.got_subcommand(name)) return action();
  } catch (const std::exception& e) {
    std::cerr << "fluidbed: error: " << e.what() << '\n';
    return 2;
  }
  return 1;
}
