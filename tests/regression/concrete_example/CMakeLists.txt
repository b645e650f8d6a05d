# examples/concrete stays true: its decks run, and the cell they load has the E and
# G of the calibration targets and, past the peak, the tensile strength it was
# calibrated to (examples/concrete/README.md).
add_test(NAME concrete_example
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check.py ${LINKFEM_EXE} ${PROJECT_SOURCE_DIR})
set_tests_properties(concrete_example PROPERTIES LABELS regression TIMEOUT 60)
