# `linkfem pack --n 200 --seed 1`: the written file is checked independently of
# the generator (φ recomputed from the file, no overlap beyond the clean-up
# tolerance, centres in the cell, same seed → same bytes), and bad arguments
# must fail with a message and exit code 1.
add_test(NAME regression_pack_n200
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_pack.py ${LINKFEM_EXE}
                 ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(regression_pack_n200 PROPERTIES LABELS regression TIMEOUT 120)
