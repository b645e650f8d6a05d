# The default quasi-static path (integration auto): a generated cell not in
# tests/data against the implicit integration, and two rotation-study cases.
add_test(NAME qs_default_path
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_default_path.py ${LINKFEM_EXE}
                 ${LINKFEM_TEST_DATA} ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(qs_default_path PROPERTIES LABELS "regression" TIMEOUT 900)
