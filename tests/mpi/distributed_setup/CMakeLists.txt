# The distributed set-up (slab scatter, link search, rattlers, METIS, migration)
# on 1 to 4 ranks against the serial whole-packing search and rattler queue.
add_executable(test_distributed_setup ${CMAKE_CURRENT_SOURCE_DIR}/test_distributed_setup.cpp)
target_link_libraries(test_distributed_setup PRIVATE linkfem GTest::gtest)
target_include_directories(test_distributed_setup PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_compile_definitions(test_distributed_setup PRIVATE LINKFEM_TEST_DATA="${LINKFEM_TEST_DATA}")
foreach(np 1 2 3 4)
  add_test(NAME distributed_setup_np${np}
           COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_MPIEXEC} -n ${np} $<TARGET_FILE:test_distributed_setup>)
  set_tests_properties(distributed_setup_np${np} PROPERTIES LABELS "mpi" PROCESSORS ${np} TIMEOUT 120)
endforeach()
