# The deck (Analysis sweep) and the command line (linkfem sweep) run one sweep
# implementation: the same arguments give the same CSV (numeric columns, timings
# excluded), and a deck re-run after an interruption resumes as the command does.
set(dir ${CMAKE_CURRENT_SOURCE_DIR})
set(out ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME sweep_deck.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${out}/deck ${out}/cli)
add_test(NAME sweep_deck.deck COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_EXE} ${dir}/deck.in -o ${out}/deck -linkfem_count_modes false)
add_test(NAME sweep_deck.cli
         COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_EXE} sweep --n 120 --seeds 1,2 --ratio 1.05,1.3 --ksr 0.25,4 --kn 2
                 --out ${out}/cli/sweep.csv --quiet -linkfem_count_modes false)
add_test(NAME sweep_deck.check
         COMMAND ${LINKFEM_PYTHON} ${dir}/check.py ${LINKFEM_EXE} ${dir}/deck.in ${out}/deck ${out}/cli/sweep.csv)
set_tests_properties(sweep_deck.clean PROPERTIES FIXTURES_SETUP sweep_deck_clean)
set_tests_properties(sweep_deck.deck PROPERTIES FIXTURES_REQUIRED sweep_deck_clean FIXTURES_SETUP sweep_deck_deck)
set_tests_properties(sweep_deck.cli PROPERTIES FIXTURES_REQUIRED sweep_deck_clean FIXTURES_SETUP sweep_deck_cli)
set_tests_properties(sweep_deck.check PROPERTIES FIXTURES_REQUIRED "sweep_deck_deck;sweep_deck_cli")
set_tests_properties(sweep_deck.clean sweep_deck.deck sweep_deck.cli sweep_deck.check PROPERTIES LABELS regression
                     TIMEOUT 300)
