# benchmarks/: Google Benchmark cases (ns per particle-step) and peer comparisons.
find_package(benchmark REQUIRED)

# DEM: ns per particle-step on the settled beds of Tables 1 and 2 (bm_dem_step.cpp).
add_executable(bm_dem_step bm_dem_step.cpp)
target_link_libraries(bm_dem_step PRIVATE fluidbed_solver benchmark::benchmark)
target_compile_definitions(bm_dem_step PRIVATE
  FLUIDBED_DEM_CACHE_DEFAULT="${CMAKE_BINARY_DIR}/dem-cache")

# Coupling overhead: whole coupling intervals against the same DEM steps alone (bm_coupled.cpp).
add_executable(bm_coupled bm_coupled.cpp)
target_link_libraries(bm_coupled PRIVATE fluidbed_solver benchmark::benchmark)

# The machine's floor for parallel work: an OpenMP region's start and join, a cache line's trip
# between cores (bm_machine.cpp).
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
add_executable(bm_machine bm_machine.cpp)
target_link_libraries(bm_machine PRIVATE benchmark::benchmark OpenMP::OpenMP_CXX Threads::Threads)

# compare_baseline.py (the regression check of ci/bench.sh runs) on hand-made fixture runs.
set(FLUIDBED_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with the standard library, for script tests")
foreach(case identical slower15 slower9 faster units_missing other_machine bad_input json_regressions
             scatter)
  add_test(NAME bench_compare_${case}
           COMMAND ${FLUIDBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_compare_baseline.py ${case})
endforeach()
