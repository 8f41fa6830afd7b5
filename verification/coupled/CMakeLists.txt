# Coupled DEM-CFD verification cases (issue 4): each folder holds its README and test.
add_executable(coupled_verify main.cpp column_expansion/test_column_expansion.cpp
                              terminal_velocity/test_terminal_velocity.cpp fixed_bed/test_fixed_bed.cpp
                              automatic_interval/test_automatic_interval.cpp
                              free_packed_bed/test_free_packed_bed.cpp
                              coupling_stability/test_coupling_stability.cpp
                              property_sweep/property_sweep.cpp
                              property_sweep/test_property_sweep.cpp)
target_link_libraries(coupled_verify PRIVATE fluidbed_solver Catch2::Catch2 nlohmann_json::nlohmann_json)
target_compile_definitions(coupled_verify PRIVATE FLUIDBED_CASE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
catch_discover_tests(coupled_verify TEST_PREFIX "coupled-verify:" PROPERTIES TIMEOUT 900)
