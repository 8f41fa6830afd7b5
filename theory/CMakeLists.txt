# theory/: drag closures and the Particle Bed Model as pure functions. Depends on GSL only.
add_library(fluidbed_theory
  src/material.cpp
  src/drag_registry.cpp
  src/pbm.cpp
  src/roots.cpp)
target_include_directories(fluidbed_theory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The paper's systems: generated from the shipped scene files (paper_systems.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/paper_systems.cmake)
fluidbed_generate_paper_systems(${PROJECT_SOURCE_DIR}/solver/scenes
                                ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_systems.inc)
target_include_directories(fluidbed_theory PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fluidbed_theory PUBLIC GSL::gsl)
# No fused multiply-add (as in solver/): det_math.hpp and the closures are inline headers, so every
# target that compiles them (the PBM, the solver, the app, the tests) gets the flag and the same
# bits, a -march=native build (FLUIDBED_NATIVE) included.
target_compile_options(fluidbed_theory PUBLIC -ffp-contract=off)

if(BUILD_TESTING)
  add_executable(theory_tests tests/main.cpp tests/test_closures.cpp tests/test_pbm.cpp
                              tests/test_material.cpp tests/test_det_math.cpp)
  target_link_libraries(theory_tests PRIVATE fluidbed_theory Catch2::Catch2)
  target_compile_definitions(theory_tests PRIVATE
    FLUIDBED_THEORY_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests/reference")
  catch_discover_tests(theory_tests TEST_PREFIX "theory:")
endif()
