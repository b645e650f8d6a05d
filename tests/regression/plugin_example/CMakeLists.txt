# The example plug-in built out of tree against an installed LinkFEM and run
# from decks (run_example.py says what is checked). Needs the whole project
# built first (it installs it into a temporary prefix).
add_test(NAME plugin_example
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_example.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_COMMAND})
# About 30 s of CPU (two small builds, ten short runs, the walk-through's
# tension to separation the longest at 5 s); the limit allows for a busy machine.
set_tests_properties(plugin_example PROPERTIES LABELS regression TIMEOUT 300)
