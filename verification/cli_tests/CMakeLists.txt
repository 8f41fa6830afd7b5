# CLI tests: the `fluidbed` executable end to end, its JSON checked by a Python script.
set(FLUIDBED_PY /usr/bin/python3)
add_test(NAME "cli:theory-json-alumina"
         COMMAND ${FLUIDBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_theory_cli.py $<TARGET_FILE:fluidbed>)
# The scene-file reference in docs/ is generated from the parameter table: it must not drift.
add_test(NAME "cli:scene-reference-up-to-date"
         COMMAND ${CMAKE_COMMAND} -DFLUIDBED=$<TARGET_FILE:fluidbed>
                 -DREFERENCE=${CMAKE_SOURCE_DIR}/docs/scene-reference.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_scene_reference.cmake)
add_test(NAME "cli:output-reference-up-to-date"
         COMMAND ${CMAKE_COMMAND} -DFLUIDBED=$<TARGET_FILE:fluidbed> -DFLAG=--output-reference
                 -DREFERENCE=${CMAKE_SOURCE_DIR}/docs/output.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_scene_reference.cmake)
add_test(NAME "cli:scene-errors"
         COMMAND ${FLUIDBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_scene_errors.py $<TARGET_FILE:fluidbed>)
# `fluidbed report DIR` on the report fixture (the generator itself is tested in reports/).
add_test(NAME "cli:report"
         COMMAND ${FLUIDBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_report_cli.py $<TARGET_FILE:fluidbed>
                 ${CMAKE_SOURCE_DIR}/reports/tests/fixture ${CMAKE_CURRENT_BINARY_DIR}/report-cli)
# `fluidbed run --from DIR`: bitwise the run that packed; packing keys checked by name.
add_test(NAME "cli:run-from-packed-bed"
         COMMAND ${FLUIDBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_run_from.py $<TARGET_FILE:fluidbed>
                 ${CMAKE_CURRENT_BINARY_DIR}/run-from)
# The scene round trip (print, run; a run folder's scene.toml run again) and `run --resume`,
# bitwise, on both shipped scenes reduced to 200 particles.
add_test(NAME "cli:scene-round-trip-and-resume"
         COMMAND ${FLUIDBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_run_resume.py $<TARGET_FILE:fluidbed>
                 ${CMAKE_CURRENT_BINARY_DIR}/run-resume)
# `fluidbed plot DIR`: the figures of a run folder, and the binary VTK files they read.
add_test(NAME "cli:plot"
         COMMAND ${FLUIDBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_plot.py $<TARGET_FILE:fluidbed>
                 ${CMAKE_CURRENT_BINARY_DIR}/plot)
# `fluidbed verify` refuses an unknown --only case, a bad --jobs, an unknown --closure and a
# rescore of another suite's folder before any case starts.
add_test(NAME "cli:verify-errors"
         COMMAND ${FLUIDBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_verify_errors.py $<TARGET_FILE:fluidbed>
                 ${CMAKE_CURRENT_BINARY_DIR}/verify-errors)
# docs/equations.md (the paper's equations -> code -> tests) is generated from the Eq. tags.
add_test(NAME "docs:equation-map-up-to-date"
         COMMAND ${FLUIDBED_PY} ${CMAKE_SOURCE_DIR}/ci/equation_map.py --check
                 ${CMAKE_SOURCE_DIR}/docs/equations.md)
# `fluidbed verify --seeds 2` on one quick case: the per-seed folders, the ensemble records and
# their verdicts recomputed independently, and a rescore that gives the same ensemble.
add_test(NAME "cli:verify-seeds"
         COMMAND ${FLUIDBED_PY} ${CMAKE_CURRENT_SOURCE_DIR}/check_verify_seeds.py $<TARGET_FILE:fluidbed>
                 ${CMAKE_CURRENT_BINARY_DIR}/verify-seeds)
set_tests_properties("cli:verify-seeds" PROPERTIES TIMEOUT 900 COST 300)
