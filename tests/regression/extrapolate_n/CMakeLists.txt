# scripts/extrapolate_n.py on synthetic N series with a known limit and exponent (no linkfem run):
# it must recover X_inf within its reported error and the finite-size exponent.
add_test(NAME extrapolate_n.synthetic
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check.py ${PROJECT_SOURCE_DIR}/scripts/extrapolate_n.py
                 ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(extrapolate_n.synthetic PROPERTIES LABELS regression TIMEOUT 60)
