# scripts/crack_planes.py (the crack-plane count of the rotation study) on
# synthetic damage with a known number of planes: none, one, two parallel, two
# crossing, a diagonal one, half a plane, scattered damage.
add_test(NAME crack_planes
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_crack_planes.py -v)
set_tests_properties(crack_planes PROPERTIES LABELS regression TIMEOUT 120)
