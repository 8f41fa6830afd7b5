# Scoring against the PBM: pure functions (no solver state, no I/O), library
# fluidbed_verification; the sphere-slab geometry is the solver's (coupling/voidage.hpp).
add_library(fluidbed_verification src/scoring.cpp src/ensemble.cpp)
target_link_libraries(fluidbed_verification PUBLIC fluidbed_solver GSL::gsl)
target_include_directories(fluidbed_verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
