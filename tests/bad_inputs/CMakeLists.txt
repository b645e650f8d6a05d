# The bad-input catalogue: every case is a deck (decks/NAME.in, most packing
# cases read packings/NAME.txt) that linkfem must refuse with exit status 1,
# before writing any output, with a message holding the text given here
# (file:line:col where the input has a place). See docs/robustness.md.
#
#   linkfem_bad_input(NAME "expected message" [extra linkfem arguments...])
# runs `linkfem decks/NAME.in [extra] -o OUT` from this folder.
function(linkfem_bad_input name expect)
  linkfem_bad_command(${name} "${expect}" decks/${name}.in ${ARGN})
endfunction()

# bad_input.NAME: `SCRIPT linkfem OUT EXPECT ARGS...` from this folder.
function(linkfem_checked_run name script timeout expect)
  add_test(NAME bad_input.${name}
           COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${LINKFEM_EXE}
                   ${CMAKE_CURRENT_BINARY_DIR}/out/${name} "${expect}" ${ARGN}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(bad_input.${name} PROPERTIES LABELS bad_input TIMEOUT ${timeout})
endfunction()

# Any command line (no deck, or a deck given with extra arguments).
function(linkfem_bad_command name expect)
  linkfem_checked_run(${name} expect_error.py 60 "${expect}" ${ARGN})
endfunction()

# ---- the deck's words: unknown names, with a suggestion
linkfem_bad_input(unknown_record
  "decks/unknown_record.in:5:1: unknown record 'Materail' (did you mean 'Material'?)")
linkfem_bad_input(unknown_key
  "decks/unknown_key.in:5:24: Material 1 (LinkElastic): unknown key 'knn' (did you mean 'kn'?)")
linkfem_bad_input(unknown_material_type
  "decks/unknown_material_type.in:5:12: unknown material type 'LinkElastc' (did you mean 'LinkElastic'?)")
linkfem_bad_input(unknown_analysis
  "decks/unknown_analysis.in:2:10: unknown analysis 'homogenisation' (did you mean 'homogenization'?)")
linkfem_bad_input(unknown_element
  "decks/unknown_element.in:4:29: Links: unknown element 'ParticleLnk' (did you mean 'ParticleLink'?)")

# ---- missing records and keys
linkfem_bad_input(missing_required_key
  "decks/missing_required_key.in:4:1: Links: missing required key 'material' (material id of the links)")
linkfem_bad_input(missing_analysis
  "decks/missing_analysis.in: no Analysis record (expected e.g. 'Analysis homogenization')")
linkfem_bad_input(no_particles "decks/no_particles.in: no particles: expected a 'Packing file \"PATH\"' record")
linkfem_bad_input(no_links "decks/no_links.in: no links: expected e.g. 'Links ratio 1.05 material 1'")
linkfem_bad_input(particles_without_cell "decks/particles_without_cell.in:3:1: Particle records need a Cell record")

# ---- wrong type or count of values
linkfem_bad_input(wrong_type "decks/wrong_type.in:4:7: Links: key 'ratio' expects a number, got word 'large'")
linkfem_bad_input(wrong_count
  "decks/wrong_count.in:4:12: Particle 0: key 'coords' expects 3 numbers, got 2 (then word 'radius')")
linkfem_bad_input(non_integer_id "decks/non_integer_id.in:4:27: Links: key 'material' expects integers, got 1.5")
linkfem_bad_input(negative_id
  "decks/negative_id.in:5:10: Material: expected a non-negative integer id after 'Material', got number -1")
linkfem_bad_input(huge_id
  "decks/huge_id.in:5:10: Material: id 4294967297 after 'Material' is too large (at most 2147483647)")
linkfem_bad_input(huge_material_ref "decks/huge_material_ref.in:4:27: Links: material must be >= 0 and <= 2147483647, got 4294967297")
linkfem_bad_input(huge_image "decks/huge_image.in:6:28: Link 0: image must be >= -2147483647 and <= 2147483647, got 4294967296")
linkfem_bad_input(cell_two_sides "decks/cell_two_sides.in:3:1: Cell expects 1 value (cube) or 3 values (Cx Cy Cz), got 2")
linkfem_bad_input(number_as_keyword
  "decks/number_as_keyword.in:4:1: expected a record keyword (a word such as 'Material'), got number 1.05")

# ---- duplicates
linkfem_bad_input(duplicate_key
  "decks/duplicate_key.in:5:39: Material 1 (LinkElastic): key 'kn' given twice (first at decks/duplicate_key.in:5:24)")
linkfem_bad_input(duplicate_material_id
  "decks/duplicate_material_id.in:6:1: duplicate Material id 1 (first defined at decks/duplicate_material_id.in:5:1)")
linkfem_bad_input(duplicate_particle_id
  "decks/duplicate_particle_id.in:5:1: duplicate Particle id 0 (first defined at decks/duplicate_particle_id.in:4:1)")
linkfem_bad_input(duplicate_link_id
  "decks/duplicate_link_id.in:7:1: duplicate Link id 0 (first defined at decks/duplicate_link_id.in:6:1)")
linkfem_bad_input(duplicate_analysis
  "decks/duplicate_analysis.in:6:1: second Analysis record (the first is at decks/duplicate_analysis.in:2:1)")
linkfem_bad_input(packing_and_particles
  "decks/packing_and_particles.in:4:1: a deck has either a Packing record or Particle records, not both")
linkfem_bad_input(file_and_generate
  "decks/file_and_generate.in:3:1: Packing: expected exactly one of 'file \"PATH\"' or 'generate n N ...'")

# ---- references to things that are not defined
linkfem_bad_input(undefined_material "decks/undefined_material.in:4:1: reference to undefined Material 2")
linkfem_bad_input(undefined_particle "decks/undefined_particle.in:6:1: Link 0 refers to undefined Particle 7")
linkfem_bad_input(self_link "decks/self_link.in:6:1: Link 0 joins a particle to itself")

# ---- values out of range, NaN and inf
linkfem_bad_input(negative_stiffness "decks/negative_stiffness.in:5:27: Material 1 (LinkElastic): kn must be > 0, got -1.0")
linkfem_bad_input(zero_stiffness "decks/zero_stiffness.in:5:27: Material 1 (LinkElastic): kn must be > 0, got 0")
linkfem_bad_input(zero_radius "decks/zero_radius.in:4:32: Particle 0: radius must be > 0, got 0")
linkfem_bad_input(negative_area "decks/negative_area.in:4:34: Links: area must be > 0, got -3.14")
linkfem_bad_input(nan_value
  "decks/nan_value.in:5:27: Material 1 (LinkElastic): key 'kn' expected a finite number, got 'nan'")
linkfem_bad_input(inf_value "decks/inf_value.in:5:27: expected a finite number, got '1e400'")
linkfem_bad_input(malformed_number "decks/malformed_number.in:4:13: expected a finite number, got '1.0.5'")
linkfem_bad_input(ratio_below_one "decks/ratio_below_one.in:4:13: Links: ratio must be >= 1, got 0.9")
linkfem_bad_input(generate_too_few "decks/generate_too_few.in:3:18: Packing: the generator needs n >= 16")

# ---- geometry: the cell and the particles
linkfem_bad_input(cell_too_small
  "decks/cell_too_small.in:6:1: interaction range 2*I_R*R = 2.1 (I_R 1.05, largest R 1) is not smaller than the smallest cell side 2")
linkfem_bad_input(coincident_particles
  "decks/coincident_particles.in:6:1: particle coincides with the particle on line 5")
linkfem_bad_input(coincident_tiny "decks/coincident_tiny.in:6:1: particle coincides with the particle on line 5")
linkfem_bad_input(particle_outside_cell
  "decks/particle_outside_cell.in:5:12: Particle 1: particle 1 lies outside the cell [0, C)")

# ---- the text itself: strings, characters, binary garbage
linkfem_bad_input(unterminated_string
  "decks/unterminated_string.in:3:14: unterminated string (a string ends with '\"' on the same line)")
linkfem_bad_input(bad_continuation
  "decks/bad_continuation.in:4:18: a backslash may only end a line")
linkfem_bad_input(bad_character "decks/bad_character.in:5:16: unexpected character in word 'Link")
linkfem_bad_input(binary_garbage "decks/binary_garbage.in:2:1: file does not look like a text deck (byte 0x00 at line 2)")
linkfem_bad_input(invalid_utf8 "decks/invalid_utf8.in:2:16: file does not look like a text deck (byte 0xc3 at line 2)")

# ---- files: missing, a folder, over the size limit
linkfem_bad_input(packing_missing
  "decks/packing_missing.in:3:9: cannot open 'packings/does_not_exist.txt': No such file or directory")
linkfem_bad_input(packing_is_folder "decks/packing_is_folder.in:3:9: 'packings' is a folder, expected a file")
linkfem_bad_input(size_limit
  "'decks/size_limit.in' is 199 bytes, over the input limit of 104 bytes (raise it with --max-input-mb N)"
  --max-input-mb 0.0001)
linkfem_bad_command(deck_missing "cannot open 'decks/no_such_deck.in': No such file or directory" decks/no_such_deck.in)
linkfem_bad_command(deck_is_folder "'decks' is a folder, expected a file" decks)
linkfem_bad_command(bad_size_limit "--max-input-mb expects a positive number, got '-5'" decks/size_limit.in --max-input-mb -5)

# ---- the sweep deck (Analysis sweep): its list records and the model records it has no use for
linkfem_bad_input(sweep_unknown_key
  "decks/sweep_unknown_key.in:4:18: Sweep: unknown key 'ksrr' (did you mean 'ksr'?)")
linkfem_bad_input(sweep_ratio_below_one
  "decks/sweep_ratio_below_one.in:4:17: Sweep: ratio values must be >= 1 (I_R: L <= 2*I_R*R), got 0.9")
linkfem_bad_input(sweep_model_record
  "decks/sweep_model_record.in:4:1: a 'Links' record does not belong in an 'Analysis sweep' deck")

# ---- more records given twice, or in the wrong combination
linkfem_bad_input(second_cell "decks/second_cell.in:4:1: second Cell record (the first is at decks/second_cell.in:3:1)")
linkfem_bad_input(second_packing
  "decks/second_packing.in:4:1: second Packing record (the first is at decks/second_packing.in:3:1)")
linkfem_bad_input(second_links "decks/second_links.in:5:1: second Links record (the first is at decks/second_links.in:4:1)")
linkfem_bad_input(second_output "decks/second_output.in:7:1: second Output record")
linkfem_bad_input(links_and_link "decks/links_and_link.in:7:1: a deck has either a Links record or Link records, not both")
linkfem_bad_input(file_with_n
  "decks/file_with_n.in:3:1: Packing: 'n', 'seed' and 'radius' belong to 'generate', not to 'file'")
linkfem_bad_input(generate_without_n "decks/generate_without_n.in:3:1: Packing: 'generate' needs 'n N'")
linkfem_bad_input(cell_zero "decks/cell_zero.in:3:1: Cell sides must be > 0")
linkfem_bad_input(material_without_type "decks/material_without_type.in:5:12: unknown material type 'kn'")
linkfem_bad_input(negative_shear_stiffness
  "decks/negative_shear_stiffness.in:5:34: Material 1 (LinkElastic): ks must be >= 0, got -0.1")
linkfem_bad_input(missing_ks
  "decks/missing_ks.in:5:1: Material 1 (LinkElastic): missing required key 'ks' (shear stiffness k_S (stress per unit strain))")
linkfem_bad_input(image_not_integer "decks/image_not_integer.in:6:28: Link 0: key 'image' expects integers, got 0.5")
linkfem_bad_input(zero_area "decks/zero_area.in:4:34: Links: area must be > 0, got 0")
linkfem_bad_input(ratio_nan "decks/ratio_nan.in:4:13: Links: key 'ratio' expected a finite number, got 'nan'")
linkfem_bad_input(analysis_unknown_key
  "decks/analysis_unknown_key.in:2:25: Analysis (homogenization): unknown key 'tolerance'")
linkfem_bad_input(output_unknown_key
  "decks/output_unknown_key.in:6:8: Output: unknown key 'dri' (did you mean 'dir'?); keys: dir")
linkfem_bad_input(plugin_missing
  "decks/plugin_missing.in:2:8: plug-in 'no_such_plugin.so' not found (looked for: decks/no_such_plugin.so)")
linkfem_bad_input(packing_empty_path "decks/packing_empty_path.in:3:9: cannot open '': No such file or directory")
linkfem_bad_command(two_decks "unexpected argument 'decks/second_links.in' (the deck is 'decks/second_cell.in')"
  decks/second_cell.in decks/second_links.in)

# ---- quasi-static load records
linkfem_bad_input(qs_no_load "decks/qs_no_load.in:2:1: Analysis quasistatic needs at least one Load record")
linkfem_bad_input(qs_zero_steps "decks/qs_zero_steps.in:6:49: Load (uniaxial): steps must be >= 1, got 0")
linkfem_bad_input(qs_zero_direction
  "decks/qs_zero_direction.in:6:1: Load (uniaxial): the load direction must be a non-zero vector")
linkfem_bad_input(qs_shear_along_normal
  "decks/qs_shear_along_normal.in:6:1: Load (shear): the shear direction must not be parallel to the plane normal")

# ---- packing files (each deck decks/pk_NAME.in reads packings/NAME.txt)
linkfem_bad_input(pk_nan "packings/nan.txt:3:1: x is not finite ('nan')")
linkfem_bad_input(pk_inf "packings/inf.txt:3:7: radius r is not finite ('inf')")
linkfem_bad_input(pk_negative_radius "packings/negative_radius.txt:3:7: radius must be positive, found -1")
linkfem_bad_input(pk_three_columns "packings/three_columns.txt:3:1: expected 4 numbers 'x y z r', found 3 words")
linkfem_bad_input(pk_not_a_number "packings/not_a_number.txt:3:5: expected a number for z, found 'one'")
linkfem_bad_input(pk_no_cell "packings/no_cell.txt: no cell: the file has no '# cell Cx Cy Cz' header and none was given")
linkfem_bad_input(pk_bad_cell_header "packings/bad_cell_header.txt:1:1: expected '# cell Cx Cy Cz' (three positive cell sides)")
linkfem_bad_input(pk_negative_cell "packings/negative_cell.txt:1:10: cell side Cy must be positive")
linkfem_bad_input(pk_second_cell "packings/second_cell.txt:3:1: second '# cell' header (the first is on line 1)")
linkfem_bad_input(pk_cell_disagrees "packings/good.txt:1:1: the file's cell (4 4 4) and the given cell (5 5 5) disagree")
linkfem_bad_input(pk_outside_cell "packings/outside_cell.txt:3:1: particle outside the cell: x = 4.2000000000000002 is not in [0, 4)")
linkfem_bad_input(pk_coincident "packings/coincident.txt:4:1: particle coincides with the particle on line 2")
linkfem_bad_input(pk_coincident_periodic "packings/coincident_periodic.txt:3:1: particle coincides with the particle on line 2")
linkfem_bad_input(pk_empty "packings/empty.txt:2: the file holds no particles")
linkfem_bad_input(pk_zero_bytes "packings/zero_bytes.txt: the file holds no particles")
linkfem_bad_input(pk_no_links
  "decks/pk_no_links.in:4:1: the packing has no load-carrying links at interaction ratio")
linkfem_bad_input(pk_yade_format "packings/yade_format.txt:1:1: unsupported format line: expected '#format x_y_z_r'")
linkfem_bad_input(pk_binary "packings/binary.txt:3:1: file does not look like a text packing (control byte 0x00)")
linkfem_bad_input(pk_five_columns "packings/five_columns.txt:3:1: expected 4 numbers 'x y z r', found 5 words")
linkfem_bad_input(pk_nan_cell "packings/nan_cell.txt:1:10: cell side Cy is not finite ('nan')")

# ---- size distributions of the generator (Packing generate ... radii "...")
linkfem_bad_input(radii_unknown "decks/radii_unknown.in:3:31: Packing: radii: unknown distribution 'gauss' (expected 'uniform RMIN RMAX'")
linkfem_bad_input(radii_negative "decks/radii_negative.in:3:31: Packing: radii: uniform: rmin must be positive and finite, got -1")
linkfem_bad_input(radii_min_above_max "decks/radii_min_above_max.in:3:31: Packing: radii: uniform: rmin 2 is larger than rmax 1")
linkfem_bad_input(radii_and_radius "decks/radii_and_radius.in:3:40: Packing: 'radius' and 'radii' exclude each other")
linkfem_bad_input(radii_sieve_bad_table "packings/sieve_decreasing.txt:4:1: sizes must increase: 2 follows 4 (line 3)")
linkfem_bad_input(radii_sieve_missing
  "decks/radii_sieve_missing.in:3:31: cannot open 'packings/no_such_sieve.txt': No such file or directory")

# ---- facet geometry of the Links record
linkfem_bad_input(power_with_ratio
  "decks/power_with_ratio.in:4:22: Links: 'ratio' does not apply to geometry power (the links are the faces of the power diagram)")
linkfem_bad_input(sphere_without_ratio "decks/sphere_without_ratio.in:4:1: Links: missing required key 'ratio'")

# ---- geometry out of the range double precision can hold (products of three lengths)
linkfem_bad_input(geometry_huge
  "decks/geometry_huge.in:4:1: the cell sides (4e+110, 4e+110, 4e+110) of the Cell and Particle records lie outside [1e-100, 1e+100]: coordinates out of range")
linkfem_bad_input(geometry_tiny
  "decks/geometry_tiny.in:3:1: the cell sides (4e-110, 4e-110, 4e-110) of the Cell and Particle records lie outside [1e-100, 1e+100]: coordinates out of range")
linkfem_bad_input(pk_huge
  "decks/pk_huge.in:3:9: the cell sides (4e+110, 4e+110, 4e+110) of 'packings/huge.txt' lie outside [1e-100, 1e+100]: coordinates out of range")
linkfem_bad_input(generate_huge_radius
  "decks/generate_huge_radius.in:3:30: Packing: radius 1e+110 lies outside [1e-100, 1e+100]: coordinates out of range")

# ---- link networks that do not carry load: refused by the homogenization,
# after the set-up (the output folder may exist, no result is written)
function(linkfem_bad_result name expect)
  linkfem_bad_command(${name} "${expect}" --after-setup decks/${name}.in ${ARGN})
endfunction()
linkfem_bad_result(not_spanning "homogenization: the link network carries no load in any direction (D_e = 0 to")
linkfem_bad_result(self_image_link
  "homogenization: the link network does not carry load in direction y (ε_yy), direction z (ε_zz), shear ε_yz, shear ε_zx, shear ε_xy (D_e has 5 eigenvalues")
linkfem_bad_result(layers_not_linked
  "homogenization: the link network does not carry load in direction y (ε_yy), direction z (ε_zz), shear ε_yz, shear ε_zx, shear ε_xy (D_e has 5 eigenvalues")

# ---- accepted with a warning (exit status 0, "linkfem: warning: ..." on stderr)
function(linkfem_warning name expect)
  linkfem_checked_run(${name} expect_warning.py 120 "${expect}" ${ARGN})
endfunction()
function(linkfem_warning_deck name expect)
  linkfem_warning(${name} "${expect}" decks/${name}.in -o ${CMAKE_CURRENT_BINARY_DIR}/out/${name})
endfunction()
linkfem_warning_deck(warn_overlap "particles 4 and 13 (input indices) overlap by 0.3 R")
linkfem_warning_deck(warn_nearly_coincident "particles 13 and 27 (input indices) are only 1e-06 R apart")
linkfem_warning_deck(warn_unequal_radii "the radii range from 1 to 1.02 (ratio 1.02)")
linkfem_warning_deck(warn_generated_sieve "the radii range from 0.502403 to 0.993166 (ratio 1.977)")
linkfem_warning_deck(warn_peak_first_step "the peak is at step 1, the first step")
linkfem_warning(warn_pack_not_converged "pack: the final relaxation stopped at its iteration limit"
  pack --n 64 --seed 1 --max-iterations 10 --out ${CMAKE_CURRENT_BINARY_DIR}/out/warn_pack_not_converged/p.txt)

# ---- a large, nearly empty cell: the link search's cell list must stay bounded
# by the number of particles, and the deck is refused for having no links.
linkfem_bad_input(huge_cell "decks/huge_cell.in:7:1: the packing has no load-carrying links")

# ---- under MPI: only rank 0 reads the packing, yet every rank must stop with
# the same error (and exit status 1) instead of waiting for the others.
function(linkfem_bad_input_mpi name np expect)
  add_test(NAME bad_input.mpi${np}.${name}
           COMMAND ${LINKFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.py ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/out/mpi${np}_${name} "${expect}" --allow-run-as-root --oversubscribe
                   -n ${np} ${LINKFEM_EXE} decks/${name}.in
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(bad_input.mpi${np}.${name} PROPERTIES LABELS "bad_input;mpi" PROCESSORS ${np} TIMEOUT 60)
endfunction()
linkfem_bad_input_mpi(pk_nan 2 "packings/nan.txt:3:1: x is not finite ('nan')")
linkfem_bad_input_mpi(cell_too_small 3
  "decks/cell_too_small.in:6:1: interaction range 2*I_R*R = 2.1 (I_R 1.05, largest R 1) is not smaller than the smallest cell side 2")
linkfem_bad_input_mpi(coincident_particles 2 "decks/coincident_particles.in:6:1: particle coincides with the particle on line 5")

# ---- inputs that are not regular files: every read stops at --max-input-mb
linkfem_bad_input(packing_dev_zero
  "decks/packing_dev_zero.in:4:9: '/dev/zero' is not a regular file and gave more than the input limit of 1048576 bytes (raise it with --max-input-mb N)"
  --max-input-mb 1)
linkfem_bad_command(deck_dev_zero
  "'/dev/zero' is not a regular file and gave more than the input limit of 1048576 bytes" /dev/zero --max-input-mb 1)
linkfem_bad_command(deck_dev_urandom
  "'/dev/urandom' is not a regular file and gave more than the input limit of 1048576 bytes" /dev/urandom --max-input-mb 1)
linkfem_bad_input(plugin_dev_null
  "decks/plugin_dev_null.in:2:8: plug-in '/dev/null': '/dev/null' is not a regular file (a device, pipe or socket), expected a shared library (.so)")
linkfem_bad_input(plugin_folder "decks/plugin_folder.in:2:8: plug-in '.': 'decks/' is a folder, expected a shared library (.so)")

# ---- the command line: unknown LinkFEM options, -linkfem_* values out of range
linkfem_bad_command(unknown_long_option
  "unknown option '--frobnicate' (usage: linkfem DECK" decks/size_limit.in --frobnicate)
linkfem_bad_command(misspelt_long_option
  "unknown option '--overwite' (did you mean '--overwrite'?)" decks/size_limit.in --overwite)
linkfem_bad_command(unknown_linkfem_option
  "unknown option '-linkfem_stabilisation' (did you mean '-linkfem_stabilization'?)"
  decks/size_limit.in -linkfem_stabilisation 1e-8)
foreach(v -1 nan 1e300 0)
  linkfem_bad_command(stabilization_${v}
    "-linkfem_stabilization expects a number in (0, 0.1], got '${v}'" decks/size_limit.in -linkfem_stabilization ${v})
endforeach()
linkfem_bad_command(stabilization_no_value
  "-linkfem_stabilization expects a number in (0, 0.1], got no value" decks/size_limit.in -linkfem_stabilization)
linkfem_bad_command(partition_unknown
  "-linkfem_partition expects one of 'metis', 'ptscotch', 'contiguous', got 'metiss' (did you mean 'metis'?)"
  decks/size_limit.in -linkfem_partition metiss)
linkfem_bad_command(stop_after_fraction
  "-linkfem_stop_after_step expects an integer in [1, 2147483647], got '2.5'" decks/size_limit.in -linkfem_stop_after_step 2.5)
linkfem_bad_command(count_modes_word
  "-linkfem_count_modes expects true or false, got 'maybe'" decks/size_limit.in -linkfem_count_modes maybe)
