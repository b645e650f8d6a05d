# Loading-unloading-reloading: secant unloading, no dissipation, rejoining the curve.
add_test(NAME qs_cycle
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_cycle.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_cycle PROPERTIES LABELS regression TIMEOUT 120)
