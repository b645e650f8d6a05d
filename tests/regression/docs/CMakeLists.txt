# The documents stay true: docs/deck-reference.md is what the binary prints.
add_test(NAME deck_reference
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.py ${LINKFEM_EXE} ${PROJECT_SOURCE_DIR})
set_tests_properties(deck_reference PROPERTIES LABELS docs TIMEOUT 30)
