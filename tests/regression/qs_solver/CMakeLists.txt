# GAMG by default beyond 200 particles, equal to LU; the direct retry of a failed linear solve.
add_test(NAME qs_solver
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_solver.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_solver PROPERTIES LABELS "regression" TIMEOUT 300)
