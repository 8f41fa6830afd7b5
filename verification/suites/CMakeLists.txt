# Suite definitions and the case runner (coupled runs scored by fluidbed_verification); the
# expectations are data in verification/gold/expectations.json (expectations.hpp).
add_library(fluidbed_verify_suites src/catalogue_quick.cpp src/catalogue_paper.cpp
            src/scenarios.cpp src/scenario_column.cpp src/scenario_regime.cpp
            src/scenario_rain_down.cpp src/scenario_curve.cpp src/driver.cpp src/records.cpp
            src/aggregates.cpp src/studies.cpp src/executor.cpp src/campaign.cpp
            src/expectations.cpp)
target_include_directories(fluidbed_verify_suites PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(fluidbed_verify_suites PRIVATE
  FLUIDBED_GOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}/verification/gold")
target_link_libraries(fluidbed_verify_suites PUBLIC fluidbed_verification fluidbed_solver
                      nlohmann_json::nlohmann_json)
