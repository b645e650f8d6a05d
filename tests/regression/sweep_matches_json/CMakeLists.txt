# A sweep row equals the homogenization.json of a single deck run, field by field.
set(dir ${CMAKE_CURRENT_SOURCE_DIR})
set(out ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME sweep_matches_json.deck
         COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_EXE} ${dir}/deck.in -o ${out}/deck --overwrite -linkfem_count_modes false)
add_test(NAME sweep_matches_json.sweep
         COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_EXE} sweep --packings ${LINKFEM_TEST_DATA}/yade_N100_s1.txt
                 --ratio 1.05,1.3 --ksr 0.25,1 --kn 2 --out ${out}/sweep/sweep.csv --quiet)
add_test(NAME sweep_matches_json.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${out}/sweep)
add_test(NAME sweep_matches_json.check
         COMMAND ${LINKFEM_PYTHON} ${dir}/check.py ${out}/deck/homogenization.json ${out}/sweep/sweep.csv)
set_tests_properties(sweep_matches_json.clean PROPERTIES FIXTURES_SETUP sweep_clean)
set_tests_properties(sweep_matches_json.sweep PROPERTIES FIXTURES_REQUIRED sweep_clean FIXTURES_SETUP sweep_csv)
set_tests_properties(sweep_matches_json.deck PROPERTIES FIXTURES_SETUP sweep_json)
set_tests_properties(sweep_matches_json.check PROPERTIES FIXTURES_REQUIRED "sweep_csv;sweep_json")
set_tests_properties(sweep_matches_json.deck sweep_matches_json.sweep sweep_matches_json.clean
                     sweep_matches_json.check PROPERTIES LABELS regression)
