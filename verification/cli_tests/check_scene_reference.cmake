# Fails when a generated reference in docs/ differs from the command that generates it:
# `fluidbed scene ${FLAG}` (--reference: docs/scene-reference.md; --output-reference:
# docs/output.md). Regenerate: build/verification/fluidbed scene FLAG > docs/FILE
if(NOT DEFINED FLAG)
  set(FLAG --reference)
endif()
execute_process(COMMAND ${FLUIDBED} scene ${FLAG} OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fluidbed scene ${FLAG} failed (${rc})")
endif()
file(READ ${REFERENCE} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "${REFERENCE} is out of date: regenerate it with "
                      "'fluidbed scene ${FLAG} > ${REFERENCE}'")
endif()
message(STATUS "${REFERENCE} matches its declaration table")
