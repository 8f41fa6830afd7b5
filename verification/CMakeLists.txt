# verification/: the verification cases (DEM, CFD, scenes) and the `fluidbed` CLI on top of all.
add_executable(fluidbed app/main.cpp app/subcommands.cpp app/cmd_theory.cpp app/cmd_run.cpp app/cmd_dem.cpp app/cmd_verify.cpp app/cmd_report.cpp)
target_link_libraries(fluidbed PRIVATE fluidbed_solver nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(fluidbed PRIVATE
  FLUIDBED_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/reports/fluidbed_report.py"
  FLUIDBED_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/reports/run_plots.py"
  FLUIDBED_PYTHON="${FLUIDBED_PYTHON}")

foreach(suite dem cfd coupled)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
if(BUILD_TESTING)
  add_subdirectory(cli_tests)
endif()

# Verification harness (issue 5): scoring library, suite definitions, `fluidbed verify`, tests.
add_subdirectory(scoring)
add_subdirectory(suites)
target_link_libraries(fluidbed PRIVATE fluidbed_verify_suites)
if(BUILD_TESTING)
  add_subdirectory(verify_tests)
  add_subdirectory(slurm)
endif()
