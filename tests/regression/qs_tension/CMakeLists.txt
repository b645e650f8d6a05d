# Uniaxial tension of the N = 100 cell: elastic slope vs homogenization, peak,
# energy balance, softening followed past the peak.
add_test(NAME qs_tension
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_tension.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_tension PROPERTIES LABELS regression TIMEOUT 180)
