# linkfem sweep on 2 and 3 ranks gives the serial rows; the packings are read or
# generated on rank 0 only, and a packing that cannot be read is skipped alike.
add_test(NAME sweep_mpi
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep_mpi.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out ${LINKFEM_MPIEXEC}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(sweep_mpi PROPERTIES LABELS "regression;mpi" PROCESSORS 3 TIMEOUT 180)
