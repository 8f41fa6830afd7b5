cmake_minimum_required(VERSION 3.25)
project(fluidbed VERSION 0.1.0 LANGUAGES CXX)

# fluidbed: DEM-CFD solver for fluidized beds, the Particle Bed Model, and the harness that
# scores the one against the other. Layers: theory <- solver <- verification (CLI lives there).

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FLUIDBED_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
option(FLUIDBED_BUILD_BENCHMARKS "Build the Google Benchmark cases" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string concatenation
# (GCC bug 105651); nothing in fluidbed calls memcpy on overlapping ranges.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(FLUIDBED_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Catch2 2 REQUIRED)
include(CTest)
include(Catch)

# Source commit, recorded in every result file: stamped at every build (ci/commit_stamp.cmake),
# so an incremental build after a pull records the commit it was built from, not the one it was
# configured at. fluidbed::solver::commit() (solver/src/version.cpp) is its one reader.
set(FLUIDBED_COMMIT_HEADER ${CMAKE_BINARY_DIR}/generated/fluidbed_commit.h)
add_custom_target(fluidbed_commit_stamp ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${FLUIDBED_COMMIT_HEADER}
          -P ${CMAKE_SOURCE_DIR}/ci/commit_stamp.cmake
  BYPRODUCTS ${FLUIDBED_COMMIT_HEADER}
  COMMENT "commit stamp")
# The Python that sees Debian's NumPy and matplotlib (a pyenv python3 on PATH does not).
set(FLUIDBED_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with NumPy and matplotlib (reports/)")

add_subdirectory(theory)
add_subdirectory(solver)
add_subdirectory(verification)
add_subdirectory(reports)
if(FLUIDBED_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
