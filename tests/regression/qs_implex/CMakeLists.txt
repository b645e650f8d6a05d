# IMPL-EX against the implicit integration, and on 2 ranks against serial.
add_test(NAME qs_implex
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_implex.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out ${LINKFEM_MPIEXEC}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_implex PROPERTIES LABELS "regression;mpi" TIMEOUT 300 PROCESSORS 2)
