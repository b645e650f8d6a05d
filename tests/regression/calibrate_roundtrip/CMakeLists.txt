# `linkfem calibrate` on four fixed 100-sphere packings (generator seeds 1, 2, 4, 6):
# the round trip, and clear refusals of targets out of the model's reach.
set(dir ${CMAKE_CURRENT_SOURCE_DIR})
set(out ${CMAKE_CURRENT_BINARY_DIR})
set(packs ${dir}/packing_N100_s1.txt,${dir}/packing_N100_s2.txt,${dir}/packing_N100_s4.txt)
set(common --packings ${packs} --check-packing ${dir}/packing_N100_s6.txt --quiet)
add_test(NAME calibrate_roundtrip.run
         COMMAND ${LINKFEM_ISOLATE} sh -c "\"$1\" calibrate --E 30e9 --nu 0.2 --ratio 1.3 $2 $3 $4 $5 --quiet --json > \"$6\""
                 sh ${LINKFEM_EXE} --packings ${packs} --check-packing ${dir}/packing_N100_s6.txt ${out}/result.json)
add_test(NAME calibrate_roundtrip.check COMMAND ${LINKFEM_PYTHON} ${dir}/check.py ${out}/result.json)
set_tests_properties(calibrate_roundtrip.run PROPERTIES FIXTURES_SETUP calibrate_json)
set_tests_properties(calibrate_roundtrip.check PROPERTIES FIXTURES_REQUIRED calibrate_json)
# Out of range: exit status 1 and a message that says why and what to do.
add_test(NAME calibrate_roundtrip.nu_too_high
         COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_EXE} calibrate --E 1 --nu 0.265 --ratio 1.3 ${common})
set_tests_properties(calibrate_roundtrip.nu_too_high PROPERTIES WILL_FAIL FALSE
  PASS_REGULAR_EXPRESSION "nu = 0.265 is above what the model reaches at I_R = 1.3.*try --ratio 1.1")
add_test(NAME calibrate_roundtrip.nu_below_minus_one
         COMMAND ${LINKFEM_ISOLATE} ${LINKFEM_EXE} calibrate --E 1 --nu -1.2 --ratio 1.3 ${common})
set_tests_properties(calibrate_roundtrip.nu_below_minus_one PROPERTIES
  PASS_REGULAR_EXPRESSION "nu = -1.2 is outside \\(-1, 0.5\\)")
set_tests_properties(calibrate_roundtrip.run calibrate_roundtrip.check calibrate_roundtrip.nu_too_high
                     calibrate_roundtrip.nu_below_minus_one PROPERTIES LABELS regression)
