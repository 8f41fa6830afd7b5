// The subcommand table: one row per subcommand, each defined in its own cmd_*.cpp.
#include "subcommand.hpp"

#include <array>

namespace fluidbed::app {

Subcommand theory_command();
Subcommand run_command();
Subcommand scene_command();
Subcommand dem_command();
Subcommand verify_command();
Subcommand report_command();
Subcommand plot_command();

std::span<const Subcommand> subcommands() {
  static const std::array table{
      theory_command(),
      run_command(),
      scene_command(),
      dem_command(),
      verify_command(),
      report_command(),
      plot_command(),
  };
  return table;
}

}  // namespace fluidbed::app
