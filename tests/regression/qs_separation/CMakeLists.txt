# Uniaxial tension of the N = 100 cell followed through the softening to
# (near) complete separation: end below 2 % of the peak, energy balance against
# the links' own damage dissipation, free stresses zero.
add_test(NAME qs_separation
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_separation.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_separation PROPERTIES LABELS regression TIMEOUT 600)
