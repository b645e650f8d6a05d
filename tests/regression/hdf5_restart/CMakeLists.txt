# The HDF5 results file against steps.csv and the model, and checkpoint/restart:
# a run stopped after step k (and one killed while running) continued with
# --restart gives the rows of the uninterrupted run.
add_test(NAME hdf5_restart
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_restart.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(hdf5_restart PROPERTIES LABELS regression TIMEOUT 240)
add_test(NAME hdf5_restart_refusals
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_refusals.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/refusals
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(hdf5_restart_refusals PROPERTIES LABELS regression TIMEOUT 60)
