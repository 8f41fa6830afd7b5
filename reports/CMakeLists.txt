# reports/: the HTML report generator (Python: NumPy, matplotlib). Nothing to build; the
# checks run the generator on reports/tests/fixture and on two degenerate folders.
if(DEFINED FLUIDBED_PYTHON)
  set(report_python "${FLUIDBED_PYTHON}")
else()
  set(report_python "/usr/bin/python3")  # Debian's Python, the one with NumPy and matplotlib
endif()
set(report_check ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_report.py)
set(report_work ${CMAKE_CURRENT_BINARY_DIR}/report-tests)

add_test(NAME report.fixture
         COMMAND ${report_python} ${report_check} --check fixture --work ${report_work}/fixture)
add_test(NAME report.missing-results
         COMMAND ${report_python} ${report_check} --check missing --work ${report_work}/missing)
add_test(NAME report.no-optional-parts
         COMMAND ${report_python} ${report_check} --check bare --work ${report_work}/bare)
add_test(NAME report.untrusted-results
         COMMAND ${report_python} ${report_check} --check untrusted --work ${report_work}/untrusted)
add_test(NAME report.ensemble
         COMMAND ${report_python} ${report_check} --check ensemble --work ${report_work}/ensemble)
