# The command line's safety: output folders (never destroy or mix an earlier
# run's results, locked against a second run, checked before the work), and
# failures that end in one clear message.
set(dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME cli_output_folder
         COMMAND ${LINKFEM_PYTHON} ${dir}/check_output_folder.py ${LINKFEM_EXE} ${LINKFEM_TEST_DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/output_folder)
set_tests_properties(cli_output_folder PROPERTIES LABELS regression TIMEOUT 180)

# One clear message, exit status as documented (docs/robustness.md).
function(linkfem_expect_exit name status expect)
  add_test(NAME cli_${name}
           COMMAND ${LINKFEM_PYTHON} ${dir}/expect_exit.py ${LINKFEM_EXE} ${status} "${expect}" ${ARGN}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/bad_inputs)
  set_tests_properties(cli_${name} PROPERTIES LABELS regression TIMEOUT 150)
endfunction()
set(out ${CMAKE_CURRENT_BINARY_DIR})
# A misspelt PETSc option is reported at the end as PETSc's -options_left
# does; LinkFEM's own -o is not PETSc's, so it is not reported.
linkfem_expect_exit(unused_petsc_option 0 "Option left: name:-ksp_typ value: cg"
                    ${PROJECT_SOURCE_DIR}/inputs/rve_elastic.in -ksp_typ cg -o ${out}/unused --overwrite)
# A packing that cannot fit in memory is refused with the figure, at once.
linkfem_expect_exit(pack_too_large 1 "pack: --n 2000000000 needs about 1e+03 GB of memory"
                    pack --n 2000000000 --seed 1 --out ${out}/never.txt)
# The packing's file is checked before the packing is made (minutes at N = 10⁶).
linkfem_expect_exit(pack_out_folder 1 "pack: --out 'decks' is a folder, expected the name of the packing file to write"
                    pack --n 1000000 --seed 1 --out decks)
linkfem_expect_exit(pack_out_unwritable 1 "pack: cannot write --out 'decks/size_limit.in/p.txt': Not a directory"
                    pack --n 1000000 --seed 1 --out decks/size_limit.in/p.txt)
