# verify:slurm: the Slurm executor on a single-node Slurm started by the test (skipped, with
# the reason, where Slurm cannot start).
add_test(NAME verify:slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:fluidbed>)
set_tests_properties(verify:slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200 COST 500)
