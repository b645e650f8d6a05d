add_test(NAME perf_work_counts
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_counts.py ${LINKFEM_EXE}
                 ${LINKFEM_TEST_DATA}/yade_N400_s1.txt ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(perf_work_counts PROPERTIES LABELS "regression;perf" TIMEOUT 300)
