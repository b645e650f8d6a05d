# results.h5 written collectively by 2 ranks holds the serial run's data (rows
# matched by particle index and link global id); a checkpoint written by 2
# ranks restarts on 1 rank and the other way round.
add_test(NAME hdf5_mpi
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_hdf5_mpi.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out ${LINKFEM_MPIEXEC}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(hdf5_mpi PROPERTIES LABELS "regression;mpi" TIMEOUT 300 PROCESSORS 2)
