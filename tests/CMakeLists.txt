find_package(GTest REQUIRED)
include(GoogleTest)

set(LINKFEM_EXE $<TARGET_FILE:linkfem_cli>)
# Every test runs under isolated.sh (its own TMPDIR and Open MPI session
# folder): a command that is not a Python script or a unit test starts with
# ${LINKFEM_ISOLATE}; test_isolation checks that none is left out.
set(LINKFEM_ISOLATE ${CMAKE_CURRENT_SOURCE_DIR}/isolated.sh)
set(LINKFEM_PYTHON ${LINKFEM_ISOLATE} /usr/bin/python3)
set(LINKFEM_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)
set(LINKFEM_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Unit tests: one executable per tests/unit/test_*.cpp, every TEST a ctest entry.
file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(src ${unit_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE linkfem GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LINKFEM_TEST_DATA="${LINKFEM_TEST_DATA}"
                             LINKFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR ${LINKFEM_ISOLATE})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# Regression, MPI and bad-input cases: each folder holds a CMakeLists.txt with
# its add_test() calls.
file(GLOB case_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt
     ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/CMakeLists.txt)
foreach(list ${case_lists})
  get_filename_component(dir ${list} DIRECTORY)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  add_subdirectory(${dir} ${CMAKE_CURRENT_BINARY_DIR}/${rel})
endforeach()

# Every test command above goes through isolated.sh.
add_test(NAME test_isolation
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_isolation.py ${CMAKE_CURRENT_BINARY_DIR}
                 ${LINKFEM_ISOLATE})
set_tests_properties(test_isolation PROPERTIES LABELS unit TIMEOUT 30)
