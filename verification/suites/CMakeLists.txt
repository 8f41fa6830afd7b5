# Suite definitions and the case runner (coupled runs scored by fluidbed_verification).
add_library(fluidbed_verify_suites src/suites.cpp src/studies.cpp src/executor.cpp
            src/campaign.cpp)
target_include_directories(fluidbed_verify_suites PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fluidbed_verify_suites PUBLIC fluidbed_verification fluidbed_solver
                      nlohmann_json::nlohmann_json)
