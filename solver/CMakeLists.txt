# solver/: the DEM-CFD solver. Depends on theory/ (closures in the coupling's hot loop).
file(GLOB_RECURSE FLUIDBED_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(fluidbed_solver ${FLUIDBED_SOLVER_SOURCES})
target_include_directories(fluidbed_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fluidbed_solver PUBLIC fluidbed_theory Eigen3::Eigen OpenMP::OpenMP_CXX)
# -fno-math-errno: sqrt without the errno branch, so loops that take roots vectorise (no change
# to any value). -ffp-contract=off: no fused multiply-add, so the instruction-set clones of the
# pair loop (src/dem/force_sweep.cpp) and a -march=native build give the portable build's bits.
# -fno-trapping-math: floating-point selects may be computed on both sides (no program here reads
# the FP exception flags), so loops with them vectorise on AVX2 as on AVX-512 (the exchange's Di
# Felice on det_math); the operations and their order, hence every value, stay the same.
set(FLUIDBED_SOLVER_FP_FLAGS -fno-math-errno -fno-trapping-math -ffp-contract=off)
target_compile_options(fluidbed_solver PRIVATE ${FLUIDBED_SOLVER_FP_FLAGS})

# DEM unit tests (Catch2 v2).
if(BUILD_TESTING)
  add_executable(dem_unit_tests tests/main.cpp tests/test_contact_models.cpp tests/test_system.cpp
                                tests/test_scene.cpp)
  target_link_libraries(dem_unit_tests PRIVATE fluidbed_solver Catch2::Catch2)
  catch_discover_tests(dem_unit_tests TEST_PREFIX "dem:")
endif()

# The instruction-set clones clear the upper vector state before they return (objdump on the
# library; GCC on x86-64 builds the clones, target_clones.hpp).
if(BUILD_TESTING AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME "solver:every AVX clone ends with vzeroupper"
           COMMAND ${FLUIDBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_clone_vzeroupper.py
                   $<TARGET_FILE:fluidbed_solver>)
endif()

# Scenes shipped with the solver (`fluidbed run water-glass`), and the TOML reader.
target_link_libraries(fluidbed_solver PUBLIC tomlplusplus::tomlplusplus)
set_source_files_properties(src/scene.cpp PROPERTIES
  COMPILE_DEFINITIONS FLUIDBED_SCENE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenes")

# Coupling unit tests: voidage weights, inlet schedule, exchange ledger.
if(BUILD_TESTING)
  add_executable(coupling_tests tests/coupling/main.cpp tests/coupling/test_voidage.cpp
                                tests/coupling/test_exchange.cpp tests/coupling/test_closure_clones.cpp
                                tests/coupling/test_coupling_stability.cpp)
  target_link_libraries(coupling_tests PRIVATE fluidbed_solver Catch2::Catch2)
  # The clone test compiles the closure loop per instruction set as the solver does: -O3 (so the
  # AVX-512 and AVX2 loops vectorise) and no fused multiply-add.
  set_source_files_properties(tests/coupling/test_closure_clones.cpp PROPERTIES
    COMPILE_OPTIONS "-O3;${FLUIDBED_SOLVER_FP_FLAGS}")
  catch_discover_tests(coupling_tests TEST_PREFIX "coupling:")
endif()

# The coupled run writes JSON summaries and records the source commit.
target_link_libraries(fluidbed_solver PUBLIC nlohmann_json::nlohmann_json)
add_dependencies(fluidbed_solver fluidbed_commit_stamp)
set_source_files_properties(src/version.cpp PROPERTIES
  OBJECT_DEPENDS ${FLUIDBED_COMMIT_HEADER}
  COMPILE_DEFINITIONS FLUIDBED_COMMIT_HEADER="${FLUIDBED_COMMIT_HEADER}")
