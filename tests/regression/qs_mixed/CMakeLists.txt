# Mixed control: free stress components stay zero in rotated uniaxial and shear
# loads; all six strains prescribed give S = D_e E.
add_test(NAME qs_mixed
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_mixed.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_mixed PROPERTIES LABELS regression TIMEOUT 120)
