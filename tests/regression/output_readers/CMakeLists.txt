# The run's VTK files, results.xmf and crack.png read back by real readers
# (VTK's XML reader from python3-vtk9, libXdmf3, h5py, matplotlib) against results.h5.
add_test(NAME output_readers
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_readers.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/out
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(output_readers PROPERTIES LABELS regression TIMEOUT 300)
