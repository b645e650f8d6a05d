# Two, three and four ranks reproduce the serial curve.
add_test(NAME qs_mpi
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out ${LINKFEM_MPIEXEC}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_mpi PROPERTIES LABELS "regression;mpi" TIMEOUT 240 PROCESSORS 4)
