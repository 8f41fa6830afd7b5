# Tests of the verification harness: scoring on synthetic inputs, and the quick suite end to end.
add_executable(verify_tests main.cpp test_scoring.cpp test_ensemble.cpp)
target_link_libraries(verify_tests PRIVATE fluidbed_verification Catch2::Catch2)
catch_discover_tests(verify_tests TEST_PREFIX "verify:")

add_test(NAME "verify:quick-suite"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_quick_suite.py
                 $<TARGET_FILE:fluidbed> ${CMAKE_BINARY_DIR}/verify-quick)
# COST: the longest tests start first (a fresh clone has no CTestCostData.txt to order by), so
# the 2-core run does not end on one of them alone.
set_tests_properties("verify:quick-suite" PROPERTIES TIMEOUT 1500 COST 1000)

# The trade study's table (error against the finest run of each knob) on synthetic case files.
add_executable(verify_studies_tests main.cpp test_trade_table.cpp test_suite_resume.cpp
                                    test_timed_schedule.cpp test_expectations.cpp
                                    test_shared_past.cpp test_campaign.cpp)
target_link_libraries(verify_studies_tests PRIVATE fluidbed_verify_suites Catch2::Catch2)
catch_discover_tests(verify_studies_tests TEST_PREFIX "verify:")

# The stability matrix, reduced to its fast cases (the main job runs all of it): every case ends
# refused, stopped or stable-and-accurate as declared, never unstable and undetected.
add_test(NAME "verify:extremes-reduced"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_extremes.py
                 $<TARGET_FILE:fluidbed> ${CMAKE_BINARY_DIR}/verify-extremes
                 dt-near-limit dt-beyond-limit dt-beyond-limit-forced paper-water-dt
                 very-soft-contacts too-soft-contacts dilute-suspension voidage-ceiling-above-1
                 voidage-floor-zero tiny-particles high-inlet-velocity-soft near-neutral-buoyancy
                 density-ratio-one negative-diameter unknown-key coupling-beyond-fluid-limit
                 coupling-beyond-relaxation)
set_tests_properties("verify:extremes-reduced" PROPERTIES TIMEOUT 600)

# Every closure against its own PBM (verification/gold/closures.py) on synthetic runs.
add_test(NAME "verify:closures-table"
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/gold/test_closures.py)
# The seed scatter of a suite's records (verification/gold/scatter.py) on synthetic runs.
add_test(NAME "verify:seed-scatter"
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/gold/test_scatter.py)
# Two solvers' seeds record by record (verification/gold/compare_seeds.py) on synthetic ensembles.
add_test(NAME "verify:compare-seeds"
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/gold/test_compare_seeds.py)
# The gold records' comparison (verification/gold/gold.py) on synthetic drifts.
add_test(NAME "verify:gold-compare"
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/gold/test_gold.py)
# The paper campaign's gold folder re-scored by this build: every stored verdict must hold
# (verification/gold/rescore_paper.py; a shifted voidage must fail).
add_test(NAME "verify:paper-gold-rescore"
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/gold/rescore_paper.py
                 $<TARGET_FILE:fluidbed>)
# Student's t, the prediction interval and Welch's test of the ensemble gold (gold/stats.py)
# against the t tables.
add_test(NAME "verify:gold-stats"
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/gold/test_stats.py)
# The ensemble gold catches a biased physics (the glass column at a seed outside the gold's,
# viscosity 10 % high) on every record whose PBM value moves beyond 1.5 critical differences.
add_test(NAME "verify:gold-catches-bias"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_gold_bias.py
                 $<TARGET_FILE:fluidbed> ${CMAKE_BINARY_DIR}/verify-gold-bias)
set_tests_properties("verify:gold-catches-bias" PROPERTIES TIMEOUT 900 COST 200)
# A build with fused multiply-adds (only the round-off moves) passes every quick record against
# the gold ensemble with no re-blessing. Long (a second build and a quick suite, ~10 min on
# 2 cores): label `long`, run with `ctest -L long`; the test command leaves it out.
add_test(NAME "verify:roundoff-build-not-flagged"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_roundoff_build.py
                 ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/roundoff-build)
set_tests_properties("verify:roundoff-build-not-flagged" PROPERTIES TIMEOUT 3600 LABELS long)
