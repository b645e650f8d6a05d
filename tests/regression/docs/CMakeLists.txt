# The documents stay true: every relative link and file path in README.md and
# docs/*.md exists; every shell and Python example runs (at the small sizes its
# doc-test comment names); docs/deck-reference.md is what the binary prints.
add_test(NAME docs_links
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
add_test(NAME docs_examples
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_examples.py ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/examples)
set_tests_properties(docs_links PROPERTIES LABELS docs TIMEOUT 30)
set_tests_properties(docs_examples PROPERTIES LABELS docs TIMEOUT 300 PROCESSORS 2)
add_test(NAME deck_reference
         COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.py ${LINKFEM_EXE} ${PROJECT_SOURCE_DIR})
set_tests_properties(deck_reference PROPERTIES LABELS docs TIMEOUT 30)
