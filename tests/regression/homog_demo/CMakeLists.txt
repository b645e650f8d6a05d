# The demo deck inputs/rve_elastic.in runs and writes a complete summary.
add_test(NAME homog_demo
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_demo.py ${LINKFEM_EXE}
                 ${PROJECT_SOURCE_DIR}/inputs/rve_elastic.in ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(homog_demo PROPERTIES LABELS regression TIMEOUT 60)
