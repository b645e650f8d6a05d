# Uniaxial tension normal to a face of the N = 100 cell with the rotation
# study's brittle material (c0 = 2e-4): a case that used to stop at 2.8 % of the
# peak (exit 4, Newton cycling at the crack's kinks) and now reaches the target
# strain through the secant retry. Free stresses zero, energy balance.
add_test(NAME qs_separation_brittle
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_brittle.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_separation_brittle PROPERTIES LABELS regression TIMEOUT 900)
