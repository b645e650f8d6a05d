# -linkfem_hardware_bound: the homogenization measures the memory bandwidth and
# one SpMV in its own run and reports its phases against them.
add_test(NAME hardware_bound
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_hardware_bound.py ${LINKFEM_EXE}
                 ${LINKFEM_TEST_DATA}/yade_N400_s1.txt ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(hardware_bound PROPERTIES LABELS regression TIMEOUT 120)
