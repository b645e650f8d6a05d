# D_e of the 400-particle packing on 2, 3 and 4 ranks equals the serial D_e to a
# relative 1e-10 (check_mpi.py runs all three).
add_test(NAME homog_mpi
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi.py ${LINKFEM_EXE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/deck.in ${CMAKE_CURRENT_BINARY_DIR}/out 2,3,4 ${LINKFEM_MPIEXEC}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(homog_mpi PROPERTIES LABELS "regression;mpi" PROCESSORS 4 TIMEOUT 120)
