# D_e with geometry power on 2 and 3 ranks equals the serial D_e to a relative
# 1e-10 (the check of homog_mpi, on a polydisperse packing with power facets).
add_test(NAME power_mpi
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/../homog_mpi/check_mpi.py ${LINKFEM_EXE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/deck.in ${CMAKE_CURRENT_BINARY_DIR}/out 2,3 ${LINKFEM_MPIEXEC}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(power_mpi PROPERTIES LABELS "regression;mpi" PROCESSORS 3 TIMEOUT 120)
