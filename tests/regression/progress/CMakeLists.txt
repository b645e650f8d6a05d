# The progress reporter of pack, sweep and calibrate: plain lines to a pipe at
# the interval LINKFEM_PROGRESS_INTERVAL sets, a live line on a terminal, none with --quiet.
add_test(NAME cli_progress
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_progress.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA})
set_tests_properties(cli_progress PROPERTIES LABELS regression TIMEOUT 120)
