// fluidbed: the command-line entry point. Subcommands come from the registry in subcommands.cpp.
#include "subcommand.hpp"
#include "fluidbed/solver/parallel.hpp"

#include <exception>
#include <iostream>
#include <map>
#include <string>

int main(int argc, char** argv) {
  // OpenMP threads wait passively (the runtime reads the policy at load: re-executes once).
  fluidbed::parallel::ensure_passive_wait(argv);
  CLI::App app{"fluidbed: DEM-CFD fluidized beds scored against the Particle Bed Model"};
  app.require_subcommand(1);
  std::map<std::string, std::function<int()>> actions;
  for (const auto& cmd : fluidbed::app::subcommands()) {
    CLI::App* sub = app.add_subcommand(std::string(cmd.name), std::string(cmd.help));
    actions[std::string(cmd.name)] = cmd.setup(*sub);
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
