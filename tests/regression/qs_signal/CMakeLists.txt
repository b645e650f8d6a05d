add_test(NAME qs_signal
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_signal.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(qs_signal PROPERTIES LABELS regression TIMEOUT 300)
