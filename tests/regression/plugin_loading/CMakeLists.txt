# Plug-in loading: the example plug-in built in this tree (for the unit tests
# in tests/unit/test_plugin_loader.cpp, which compare it with the compiled-in
# law) and bad plug-ins, each with the error it must give.
set(plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
function(linkfem_test_plugin target output source)
  add_library(${target} MODULE ${source})
  target_link_libraries(${target} PRIVATE linkfem)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output} LIBRARY_OUTPUT_DIRECTORY ${plugin_dir})
endfunction()
set(mc_source ${PROJECT_SOURCE_DIR}/examples/plugins/mohr_coulomb/mohr_coulomb.cpp)
linkfem_test_plugin(test_plugin_mohr_coulomb mohr_coulomb ${mc_source})
# The same file under another name: registers MohrCoulombDamage a second time.
linkfem_test_plugin(test_plugin_mohr_coulomb_copy mohr_coulomb_copy ${mc_source})
# The guide's BrittleLink (docs/writing-a-material.md), for its tangent and dissipation.
linkfem_test_plugin(test_plugin_brittle_link brittle_link ${PROJECT_SOURCE_DIR}/examples/plugins/brittle_link/brittle_link.cpp)
set(bad_plugins bad_version no_register no_entry clash_builtin throws empty static_registrar throwing_material)
set(plugin_targets test_plugin_mohr_coulomb test_plugin_mohr_coulomb_copy test_plugin_brittle_link)
foreach(bad ${bad_plugins})
  linkfem_test_plugin(test_plugin_${bad} ${bad} ${CMAKE_CURRENT_SOURCE_DIR}/plugins/${bad}.cpp)
  list(APPEND plugin_targets test_plugin_${bad})
endforeach()

if(TARGET test_plugin_loader)
  add_dependencies(test_plugin_loader ${plugin_targets})
  target_compile_definitions(test_plugin_loader PRIVATE LINKFEM_TEST_PLUGIN_DIR="${plugin_dir}")
endif()

# `linkfem --list --plugin LIB` names the origin of every material.
add_test(NAME plugin_list COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_EXE} --list --plugin ${plugin_dir}/libmohr_coulomb.so)
set_tests_properties(plugin_list PROPERTIES LABELS regression TIMEOUT 30
  PASS_REGULAR_EXPRESSION "LinkElastic  \\[built-in\\].*MohrCoulombDamage  \\[[^]]*/libmohr_coulomb\\.so\\]")
# A deck whose plug-in clashes with a built-in material stops with the plug-in's name and the record's place.
add_test(NAME plugin_clash_deck COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_EXE} ${CMAKE_CURRENT_SOURCE_DIR}/clash.in)
set_tests_properties(plugin_clash_deck PROPERTIES LABELS regression TIMEOUT 30 ENVIRONMENT LINKFEM_PLUGIN_PATH=${plugin_dir}
  PASS_REGULAR_EXPRESSION "clash\\.in:[0-9]+:[0-9]+: plug-in '[^']*/libclash_builtin\\.so' registers material 'LinkElastic', which is already registered \\(built-in\\)")
# A deck with a plug-in material that linkfem must refuse (exit 1, before any
# work) with `expect` in its message.
function(plugin_bad_deck name expect)
  add_test(NAME plugin_${name}
           COMMAND ${LINKFEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/bad_inputs/expect_error.py ${LINKFEM_EXE}
                   ${CMAKE_CURRENT_BINARY_DIR}/out/${name} "${expect}" ${name}.in
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(plugin_${name} PROPERTIES LABELS regression TIMEOUT 30
    ENVIRONMENT LINKFEM_PLUGIN_PATH=${plugin_dir})
endfunction()
# integration implex with a material that cannot extrapolate its history: exit 1 at the Material record.
plugin_bad_deck(implex_unsupported "implex_unsupported.in:10:1: material 1 (MohrCoulombDamage) has no IMPL-EX stress update")
# A plug-in material whose constructor throws: exit 1 at its Material record,
# naming the material and the plug-in.
plugin_bad_deck(ctor_throws
  "ctor_throws.in:9:1: Material 1 (ThrowingLink, from plug-in '${plugin_dir}/libthrowing_material.so'): its constructor failed: cannot open my calibration table 'table.dat'")
# ... and one that throws inside evaluate() during a quasi-static step: one
# message (exit 2), no PETSc traceback, naming the Material record, the
# material, the plug-in's library and the call, then what was thrown (the
# default integration asks for the IMPL-EX update, which for a material
# without history is evaluate()).
add_test(NAME plugin_evaluate_throws
         COMMAND ${LINKFEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/regression/cli_safety/expect_exit.py ${LINKFEM_EXE}
                 2 "linkfem: error (rank 0): evaluate_throws.in:7:1: Material 1 (ThrowingLink, from plug-in '${plugin_dir}/libthrowing_material.so'): evaluate_extrapolated() failed: ThrowingLink: strain table ends at 1e-5"
                 evaluate_throws.in -o ${CMAKE_CURRENT_BINARY_DIR}/out/evaluate_throws --overwrite
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
# (PETSc's report of where SNESSolve stopped would add nothing to it.)
set_tests_properties(plugin_evaluate_throws PROPERTIES LABELS regression TIMEOUT 60
  ENVIRONMENT LINKFEM_PLUGIN_PATH=${plugin_dir} FAIL_REGULAR_EXPRESSION "PETSc error|SNESSolve")
