# D_e of the 400-particle packing on 2, 3 and 4 ranks (METIS) and on 3 ranks
# partitioned by PT-Scotch equals the serial D_e to a relative 1e-10.
add_test(NAME homog_mpi
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi.py ${LINKFEM_EXE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/deck.in ${CMAKE_CURRENT_BINARY_DIR}/out 2,3,4,3:ptscotch ${LINKFEM_MPIEXEC}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(homog_mpi PROPERTIES LABELS "regression;mpi" PROCESSORS 4 TIMEOUT 120)
