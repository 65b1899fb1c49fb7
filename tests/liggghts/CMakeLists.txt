# LIGGGHTS runs of the sintering models: two spheres against the exact solution, the explicit
# stability limit, sliding decay, walls, MPI, plugin, restart and bad input.
add_executable(two_sphere_check two_sphere_check.cpp)
target_link_libraries(two_sphere_check PRIVATE sintering_law)
target_compile_options(two_sphere_check PRIVATE ${SINTER_WARNINGS})

set(RUN ${CMAKE_CURRENT_SOURCE_DIR}/run_two_spheres.sh)
set(CASES ${PROJECT_SOURCE_DIR}/cases)
set(WORK ${CMAKE_CURRENT_BINARY_DIR}/work)

# name, then -var pairs of in.two_spheres (the checker takes the same values).
function(two_sphere_test name)
  add_test(NAME two_spheres.${name}
           COMMAND ${RUN} ${CASES}/two_spheres/in.two_spheres $<TARGET_FILE:liggghts-sinter> $<TARGET_FILE:two_sphere_check> ${CASES} ${WORK}/${name} ${ARGN})
  set_tests_properties(two_spheres.${name} PROPERTIES LABELS liggghts)
endfunction()

two_sphere_test(implicit_equal_1050C radius1 22e-6 radius2 22e-6 temperature 1323.15 beta 1 dt 10 eta 0 h0 0.01 tend 3e5 integrator implicit)
two_sphere_test(implicit_unequal_850C radius1 22e-6 radius2 40e-6 temperature 1123.15 beta 1e12 dt 20 eta 0.4 h0 0.02 tend 2e6 integrator implicit)
two_sphere_test(implicit_paper_beta_dt radius1 22e-6 radius2 22e-6 temperature 1323.15 beta 1e12 dt 1 eta 0.001 h0 0.02 tend 2e5 integrator implicit)
two_sphere_test(quasistatic_equal_1050C radius1 22e-6 radius2 22e-6 temperature 1323.15 beta 1 dt 10 eta 0 h0 0.01 tend 3e5 integrator quasistatic)
two_sphere_test(quasistatic_unequal_950C radius1 22e-6 radius2 40e-6 temperature 1223.15 beta 1 dt 20 eta 0.4 h0 0.02 tend 1e6 integrator quasistatic)
two_sphere_test(quasistatic_no_averaging radius1 22e-6 radius2 22e-6 temperature 1323.15 beta 1 dt 10 eta 0 h0 0.01 tend 3e5 integrator quasistatic neckAveraging no)
two_sphere_test(quasistatic_paper_beta radius1 30e-6 radius2 30e-6 temperature 1323.15 beta 1e12 dt 1 eta 0.001 h0 0.02 tend 2e5 integrator quasistatic)
# fix sinter/implicit retry yes: 5/7 um spheres at dt = 60 s would move more than maxDisplacement = 0.01 R in the
# first step (refused without retry, see refuse.implicit_displacement_without_retry); the step is solved again
# with a halved dt, then fix sinter/adapt lets it grow: exact (neck averaging).
two_sphere_test(quasistatic_retry_small_spheres radius1 5e-6 radius2 7e-6 temperature 1173.15 eta 0.7 h0 0.005 tend 2e4
                integrator quasistatic beta 1 dt 60 maxDisplacement 0.01 retry yes timestepping adaptive neckChange 0.001
                dtMin 1e-3 dtMax 1e4)
# Adaptive time steps (fix sinter/adapt) with both implicit integrators, from 0.1 s up to 1e4 s.
two_sphere_test(adaptive_quasistatic radius1 22e-6 radius2 22e-6 temperature 1323.15 beta 1 dt 0.1 eta 0 h0 0.01 tend 3e5
                integrator quasistatic timestepping adaptive neckChange 0.01 dtMin 1e-3 dtMax 1e4)
two_sphere_test(adaptive_implicit_unequal radius1 22e-6 radius2 40e-6 temperature 1223.15 beta 1e12 dt 0.1 eta 0.4 h0 0.02
                tend 1e6 integrator implicit timestepping adaptive neckChange 0.005 dtMin 1e-3 dtMax 1e4)
two_sphere_test(sliding_decay_implicit radius1 22e-6 radius2 22e-6 temperature 1323.15 beta 1e18 dt 0.002 eta 1 h0 0.05 tend 10 ut0 1e-8 integrator implicit)
two_sphere_test(sliding_decay_explicit radius1 22e-6 radius2 30e-6 temperature 1323.15 beta 1e18 dt 0.002 eta 0.5 h0 0.05 tend 12 ut0 1e-8 integrator explicit)
# A heating schedule: variable sinteringTemperature rising 850 -> 1050 C, against the exact solution in
# the reduced time; and a constant schedule gives exactly the run with the constant property.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/overrides/ramp.in
     "unfix sinterTemperature\nvariable sinteringTemperature equal \${temperature}+\${ramp}*step*\${dt}\n")
two_sphere_test(schedule_ramp_850_to_1050C radius1 22e-6 radius2 22e-6 temperature 1123.15 ramp 0.002 beta 1 dt 10 eta 0
                h0 0.01 tend 1e5 integrator implicit overrides ${CMAKE_CURRENT_BINARY_DIR}/overrides/ramp.in)
set(SAME ${CMAKE_CURRENT_SOURCE_DIR}/same_csv.sh)
add_test(NAME two_spheres.schedule_constant_equals_property
         COMMAND ${SAME} ${WORK}/schedule_constant 0 $<TARGET_FILE:liggghts-sinter> ${CASES} tend 1e4
                 -- tend 1e4 ramp 0 overrides ${CMAKE_CURRENT_BINARY_DIR}/overrides/ramp.in)
# i-j symmetry: exchanging the two spheres' radii (and masses) leaves h(t) unchanged.
add_test(NAME two_spheres.symmetry_swapped_radii
         COMMAND ${SAME} ${WORK}/symmetry 1e-9 $<TARGET_FILE:liggghts-sinter> ${CASES} radius1 22e-6 radius2 40e-6 eta 0.4 tend 1e5
                 -- radius1 40e-6 radius2 22e-6 eta 0.4 tend 1e5)
set_tests_properties(two_spheres.schedule_constant_equals_property two_spheres.symmetry_swapped_radii PROPERTIES LABELS liggghts)

# A sphere on a primitive and on a mesh wall: the same law with R* = 2 R, meff = m.
foreach(wall primitive mesh)
  foreach(dashpot on off)
    add_test(NAME sphere_wall.${wall}_dashpot_${dashpot}
             COMMAND ${RUN} ${CMAKE_CURRENT_SOURCE_DIR}/in.sphere_wall $<TARGET_FILE:liggghts-sinter> $<TARGET_FILE:two_sphere_check>
                     ${CASES} ${WORK}/wall_${wall}_${dashpot} wall ${wall} dashpot ${dashpot} radius1 22e-6 temperature 1323.15
                     beta 1e19 dt 2 h0 0.02 tend 1e6)
    set_tests_properties(sphere_wall.${wall}_dashpot_${dashpot} PROPERTIES LABELS liggghts)
  endforeach()
endforeach()
# The first force pass of a script (the set-up of its first run) gives a wall contact the same force as a later
# pass at the same positions: LIGGGHTS had reset the contact counts between the set-up's pair pass and its wall
# pass, so the wall's implicit dashpot took sphere 1 (on the wall, touching sphere 2) for free of contacts (its
# force differed by 25 %, and a run from a restart file differed from the uninterrupted one by 1e-4).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/overrides/in.wall_first_pass "units si\natom_style granular\natom_modify map array\n"
     "boundary f f f\nnewton off\ncommunicate single vel yes\nregion box block -1e-4 1e-4 -1e-4 1e-4 -1e-4 1.5e-4 units box\n"
     "create_box 1 box\ncreate_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single 1e-6 0 4.35e-5 units box\n"
     "set atom * diameter 4.4e-5 density 8.96e15\nvariable temperature index 1323.15\nvariable eta index 0.4\n"
     "variable beta index 1e12\ninclude ${CASES}/include/copper.in\nneighbor 4e-6 bin\n"
     "pair_style gran model sintering tangential sintering\npair_coeff * *\n"
     "fix wall all wall/gran model sintering tangential sintering primitive type 1 zplane -2.17e-5\n"
     "fix integrate all nve/sphere\ntimestep 1\nrun 0\n"
     "write_dump all custom first.dump id fx fy fz modify sort id format '%d %.17g %.17g %.17g'\nrun 0\n"
     "write_dump all custom second.dump id fx fy fz modify sort id format '%d %.17g %.17g %.17g'\n")
add_test(NAME sphere_wall.first_pass_counts
         COMMAND bash -c "mkdir -p '${WORK}/wall_first_pass' && cd '${WORK}/wall_first_pass' && rm -f first.dump second.dump && $<TARGET_FILE:liggghts-sinter> -in ${CMAKE_CURRENT_BINARY_DIR}/overrides/in.wall_first_pass -log none -echo none > run.out 2>&1 && cmp first.dump second.dump && echo same")
set_tests_properties(sphere_wall.first_pass_counts PROPERTIES LABELS liggghts PASS_REGULAR_EXPRESSION "^same\n$")
# Walls in fix sinter/implicit: massless (beta = 1, neck averaging: exact at any dt), and with eta > 0 and
# plain backward Euler; a moving wall and a wall of another model are refused.
foreach(wall primitive mesh)
  add_test(NAME sphere_wall.${wall}_quasistatic
           COMMAND ${RUN} ${CMAKE_CURRENT_SOURCE_DIR}/in.sphere_wall $<TARGET_FILE:liggghts-sinter> $<TARGET_FILE:two_sphere_check>
                   ${CASES} ${WORK}/wall_${wall}_quasistatic wall ${wall} integrator sinter/implicit radius1 22e-6
                   temperature 1323.15 beta 1 dt 10 h0 0.01 tend 3e5)
  set_tests_properties(sphere_wall.${wall}_quasistatic PROPERTIES LABELS liggghts)
endforeach()
add_test(NAME sphere_wall.primitive_quasistatic_no_averaging
         COMMAND ${RUN} ${CMAKE_CURRENT_SOURCE_DIR}/in.sphere_wall $<TARGET_FILE:liggghts-sinter> $<TARGET_FILE:two_sphere_check>
                 ${CASES} ${WORK}/wall_quasistatic_no_averaging wall primitive "integrator" "sinter/implicit neckAveraging no"
                 radius1 30e-6 temperature 1223.15 beta 1 dt 20 eta 0.4 h0 0.02 tend 1e6)
set_tests_properties(sphere_wall.primitive_quasistatic_no_averaging PROPERTIES LABELS liggghts)
# fix sinter/adapt follows the neck of a wall contact (with either implicit integrator).
foreach(pair "primitive;nve/sphere" "mesh;sinter/implicit neckAveraging no")
  list(GET pair 0 wall)
  list(GET pair 1 integrator)
  add_test(NAME sphere_wall.${wall}_adaptive
           COMMAND ${RUN} ${CMAKE_CURRENT_SOURCE_DIR}/in.sphere_wall $<TARGET_FILE:liggghts-sinter> $<TARGET_FILE:two_sphere_check>
                   ${CASES} ${WORK}/wall_${wall}_adaptive wall ${wall} integrator ${integrator} timestepping adaptive
                   neckChange 0.01 dtMin 1e-3 dtMax 1e4 radius1 22e-6 temperature 1323.15 beta 1e12 dt 0.1 h0 0.02 tend 1e6)
  set_tests_properties(sphere_wall.${wall}_adaptive PROPERTIES LABELS liggghts)
endforeach()
two_sphere_test(explicit_equal_950C radius1 30e-6 radius2 30e-6 temperature 1223.15 beta 1e19 dt 1 eta 0 h0 0.02 tend 4e5 integrator explicit)
two_sphere_test(explicit_unequal_1050C radius1 20e-6 radius2 35e-6 temperature 1323.15 beta 1e19 dt 1 eta 0 h0 0.02 tend 2e5 integrator explicit)

# Every factor at its extremes: each run finishes inside its error bound or is refused with advice.
add_test(NAME extremes.two_spheres
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/extremes.sh $<TARGET_FILE:liggghts-sinter> $<TARGET_FILE:two_sphere_check> ${CASES}
                 ${WORK}/extremes)
set_tests_properties(extremes.two_spheres PROPERTIES LABELS liggghts TIMEOUT 900)

# Refusals: LIGGGHTS must stop with a message naming the parameter, the value and the range.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
set(TWO_SPHERES -in ${CASES}/two_spheres/in.two_spheres -log none -echo none -var cases ${CASES} -var tend 100 -var out two_spheres.csv)
function(refusal_test name pattern)
  add_test(NAME refuse.${name} COMMAND ${EXPECT} ${WORK}/refuse_${name} ${pattern} $<TARGET_FILE:liggghts-sinter> ${TWO_SPHERES} ${ARGN})
  set_tests_properties(refuse.${name} PROPERTIES LABELS liggghts)
endfunction()

set(SPHERE_WALL -in ${CMAKE_CURRENT_SOURCE_DIR}/in.sphere_wall -log none -echo none -var cases ${CASES}
    -var here ${CMAKE_CURRENT_SOURCE_DIR} -var integrator sinter/implicit -var tend 100)
add_test(NAME refuse.implicit_moving_wall COMMAND ${EXPECT} ${WORK}/refuse_implicit_moving_wall
         "the wall touching atom 1 moves \\(velocity 1e-09 0 0 m/s\\); the implicit solve takes walls at rest"
         $<TARGET_FILE:liggghts-sinter> ${SPHERE_WALL} -var wall moving)
add_test(NAME refuse.implicit_hertz_wall COMMAND ${EXPECT} ${WORK}/refuse_implicit_hertz_wall
         "solves the sintering law only. fix wall \\(wall/gran\\) must use model sintering"
         $<TARGET_FILE:liggghts-sinter> ${SPHERE_WALL} -var wall hertz)
set_tests_properties(refuse.implicit_moving_wall refuse.implicit_hertz_wall PROPERTIES LABELS liggghts)
# Runs stopped on one rank (a contact, a particle) keep their message with output in files, as in batch jobs.
set(EXPECT_LOGGED ${CMAKE_CURRENT_SOURCE_DIR}/expect_error_logged.sh)
add_test(NAME refuse.logged_explicit_below_limit COMMAND ${EXPECT_LOGGED} ${WORK}/refuse_logged_explicit
         "ERROR on proc 0: sintering: explicit normal dashpot unstable at the contact of atom 1 with atom 2"
         $<TARGET_FILE:liggghts-sinter> ${TWO_SPHERES} -var integrator explicit -var beta 1e14 -var dt 1 -var tend 1000)
add_test(NAME refuse.logged_implicit_moving_wall COMMAND ${EXPECT_LOGGED} ${WORK}/refuse_logged_moving_wall
         "ERROR on proc 0: fix sinter/implicit: the wall touching atom 1 moves"
         $<TARGET_FILE:liggghts-sinter> ${SPHERE_WALL} -var wall moving)
set_tests_properties(refuse.logged_explicit_below_limit refuse.logged_implicit_moving_wall PROPERTIES LABELS liggghts)
# LIGGGHTS' own stops on one rank (error->one, e.g. a missing input script) end in MPI_Abort, which had
# dropped the message still buffered for a redirected standard output: liggghts-sinter and the plugin
# flush every stream first (contact_models/mpi_abort_flush.cpp). LIGGGHTS writes these to the screen only.
file(WRITE ${OVERRIDES}/missing_include.in "print 'before the stop'\ninclude ${WORK}/no_such_file.in\n")
# The two-sphere case's own settings: a run shorter than half a step (it wrote a CSV of its header only),
# and a radius of 0 (LIGGGHTS: "Fix nve/sphere requires extended particles").
refusal_test(two_spheres_tend_below_step "ERROR: tend = 100 s is less than half the time step dt = 1000 s: no step would run" -var dt 1000)
refusal_test(two_spheres_radius_zero "ERROR: radius1 = 0 m, radius2 = 22e-6 m: both must be in \\(0, inf\\)" -var radius1 0)
# Under fix sinter/adapt the overlap-jump stop points to its bounds (it had recommended the fix running).
refusal_test(overlap_jump_under_adapt "Choose timestep <= 0.140134 s \\(fix sinter/adapt: a smaller dtMin, dtMax or neckChange\\), or a larger massScaling"
             -var integrator implicit -var timestepping adaptive -var beta 1e12 -var dtMax 1e5 -var h0 0.0001 -var tend 1e6)
function(liggghts_stop_test name runner)
  add_test(NAME refuse.liggghts_stop_kept_${name}
           COMMAND bash -c "${runner} -in ${OVERRIDES}/missing_include.in -log none > '${WORK}/missing_include_${name}.out' 2>&1; echo \"status $?\"; grep -E '^(before the stop|ERROR on proc 0: Cannot open input script)' '${WORK}/missing_include_${name}.out'")
  set_tests_properties(refuse.liggghts_stop_kept_${name} PROPERTIES LABELS liggghts PASS_REGULAR_EXPRESSION
                       "^status 1\nbefore the stop\nERROR on proc 0: Cannot open input script [^\n]*no_such_file.in")
endfunction()
liggghts_stop_test(liggghts_sinter "$<TARGET_FILE:liggghts-sinter>")
liggghts_stop_test(plugin "env LD_PRELOAD=$<TARGET_FILE:liggghts_sintering> liggghts")
add_test(NAME refuse.implicit_displacement_without_retry COMMAND ${EXPECT} ${WORK}/refuse_displacement_without_retry
         "fix sinter/implicit: atom 1 would move by 0.0705005 radii in one step \\(dt = 300 s\\), more than maxDisplacement = 0.05"
         $<TARGET_FILE:liggghts-sinter> -in ${CASES}/two_spheres/in.two_spheres -log none -echo none -var cases ${CASES}
         -var out two_spheres.csv -var radius1 5e-6 -var radius2 7e-6 -var temperature 1173.15 -var eta 0.7 -var h0 0.005
         -var integrator quasistatic -var beta 1 -var dt 300 -var tend 1e4)
set_tests_properties(refuse.implicit_displacement_without_retry PROPERTIES LABELS liggghts)
refusal_test(explicit_below_limit "explicit normal dashpot unstable at the contact of atom 1 with atom 2: c dt / m = [0-9.e+]+ > 2 .*Stable here: massScaling >= [0-9.e+]+ .* or timestep <= [0-9.e+-]+ s"
             -var integrator explicit -var beta 1e14 -var dt 1 -var tend 1000)
refusal_test(explicit_sliding "explicit tangential dashpot unstable .*massScaling = 1e\\+15"
             -var integrator explicit -var beta 1e15 -var dt 1 -var eta 2 -var h0 0.001 -var ut0 1e-6 -var tend 10)
refusal_test(temperature_zero "sinteringTemperature = 0 is outside the accepted range \\(0, inf\\) K" -var temperature 0)
refusal_test(temperature_negative "sinteringTemperature = -100 is outside the accepted range \\(0, inf\\) K" -var temperature -100)
refusal_test(temperature_infinite "sinteringTemperature = inf is not finite. it must lie in the accepted range \\(0, inf\\) K" -var temperature 1e999)
refusal_test(dihedral_zero "dihedralAngle = 0 is outside the accepted range \\(0, 180\\) degrees" -var dihedral 0)
refusal_test(dihedral_180 "dihedralAngle = 180 is outside the accepted range \\(0, 180\\) degrees" -var dihedral 180)
refusal_test(dihedral_negative "dihedralAngle = -10 is outside the accepted range \\(0, 180\\) degrees" -var dihedral -10)
refusal_test(eta_negative "tangentialViscosity = -0.5 is outside the accepted range \\[0, inf\\) 1" -var eta -0.5)
refusal_test(eta_infinite "tangentialViscosity = inf is not finite" -var eta 1e400)
refusal_test(integrator_unknown "integrator_leapfrog.in" -var integrator leapfrog)

# Each property missing in turn (an overrides file that unfixes it), and the temperature twice.
set(OVERRIDES ${CMAKE_CURRENT_BINARY_DIR}/overrides)
foreach(pair "sinterDiffusivity;boundaryDiffusivity" "sinterActivation;activationEnergy"
        "sinterAtomicVolume;atomicVolume" "sinterSurfaceEnergy;solidSurfaceEnergy" "sinterDihedral;dihedralAngle"
        "sinterViscosity;tangentialViscosity" "sinterTemperature;sinteringTemperature")
  list(GET pair 0 fix_id)
  list(GET pair 1 property)
  file(WRITE ${OVERRIDES}/drop_${property}.in "unfix ${fix_id}\n")
  refusal_test(missing_${property} "missing property ${property} \\(.*\\). define it with 'fix ID all property/global ${property}"
               -var overrides ${OVERRIDES}/drop_${property}.in)
endforeach()
file(WRITE ${OVERRIDES}/temperature_twice.in "variable sinteringTemperature equal 1323.15\n")
refusal_test(temperature_twice "the temperature is given twice" -var overrides ${OVERRIDES}/temperature_twice.in)
file(WRITE ${OVERRIDES}/schedule_infinite.in "unfix sinterTemperature\nvariable sinteringTemperature equal 1323.15*exp(1000*(step>5))\n")
refusal_test(schedule_infinite "variable sinteringTemperature at step 6: sinteringTemperature = inf is not finite"
             -var overrides ${OVERRIDES}/schedule_infinite.in)

# A model keyword without its value or with a bad one: LIGGGHTS' own parser read past the end of the line
# (a crash for fix wall/gran) or took any text for a number.
file(WRITE ${OVERRIDES}/wall_keyword_without_value.in
     "fix w all wall/gran model sintering tangential sintering primitive type 1 zplane -1e-3 maxOverlapChange\n")
refusal_test(wall_keyword_without_value "sintering: maxOverlapChange needs a value \\(a number in \\[0, inf\\), 0 = off\\)"
             -var overrides ${OVERRIDES}/wall_keyword_without_value.in)
file(WRITE ${OVERRIDES}/pair_keyword_bad_value.in "pair_style gran model sintering tangential sintering maxOverlapChange abc\n")
# A mesh of an atom type beyond create_box's (LIGGGHTS does not check it): its properties had been read from beyond
# the per-type-pair tables.
file(WRITE ${OVERRIDES}/mesh_type_beyond.in
     "fix plane all mesh/surface file ${CMAKE_CURRENT_SOURCE_DIR}/plane.stl type 2 move 0 0 -2.1e-5\n"
     "fix w all wall/gran model sintering tangential sintering mesh n_meshes 1 meshes plane\n")
refusal_test(mesh_type_beyond "sintering: the wall touching atom 1 has atom type 2, outside the atom types \\[1, 1\\] whose properties are defined"
             -var overrides ${OVERRIDES}/mesh_type_beyond.in)
refusal_test(pair_keyword_bad_value "sintering: maxOverlapChange = abc is not a number in \\[0, inf\\), 0 = off"
             -var overrides ${OVERRIDES}/pair_keyword_bad_value.in)
file(WRITE ${OVERRIDES}/pair_keyword_without_value.in "pair_style gran model sintering tangential sintering implicitDashpot\n")
refusal_test(pair_keyword_without_value "sintering: implicitDashpot needs a value \\(on or off\\)"
             -var overrides ${OVERRIDES}/pair_keyword_without_value.in)
# Values inside their ranges whose Delta_b (Eq. 2c) leaves the doubles (had run on with NaN forces), a
# time step backwards (had run time backwards), and spheres placed into each other (a NaN direction at
# coinciding centres).
# A temperature (20 K) whose dashpots (1e275 N s/m) overflow the solve's products with a sliding velocity names
# them and the temperature (it had been "conjugate gradients stopped after 0 iterations with relative residual inf;
# raise maxIterations").
refusal_test(implicit_overflow "the solve at step 1 left the doubles \\(relative residual inf after 0 iterations\\): its contacts have dashpots up to [0-9.e+]+ N s/m .* at sinteringTemperature = 20 K"
             -var integrator quasistatic -var temperature 20 -var un0 1e-9 -var ut0 1e-9 -var eta 0.4)
refusal_test(diffusion_underflow "at T = 10 K the diffusion parameter Delta_b = .* is 0 m\\^5/\\(N s\\)" -var temperature 10)
# Test refuse.NAME: a script of two touching 22 um copper spheres (types 1 and SECOND of TYPES) with
# Table 1's material, then the lines given after SECOND, stops with a message matching EXPECTED.
function(two_sphere_refusal name expected types second)
  file(WRITE ${OVERRIDES}/in.${name} "units si\natom_style granular\natom_modify map array\nboundary f f f\n"
       "newton off\ncommunicate single vel yes\nregion box block -1e-4 1e-4 -1e-4 1e-4 -1e-4 1e-4 units box\n"
       "create_box ${types} box\ncreate_atoms 1 single 0 0 0 units box\n"
       "create_atoms ${second} single 4.3e-5 0 0 units box\n"
       "set atom * diameter 4.4e-5 density 8960\nvariable temperature index 1323.15\nvariable eta index 0\n"
       "variable beta index 1\ninclude ${CASES}/include/copper.in\nneighbor 4e-6 bin\n" ${ARGN})
  add_test(NAME refuse.${name} COMMAND ${EXPECT} ${WORK}/refuse_${name} "${expected}"
           $<TARGET_FILE:liggghts-sinter> -in ${OVERRIDES}/in.${name} -log none -echo none)
  set_tests_properties(refuse.${name} PROPERTIES LABELS liggghts)
endfunction()
two_sphere_refusal(timestep_negative "timestep = -1 s at step 0 is outside the accepted range \\(0, 1e20\\] s" 1 1
                   "pair_style gran model sintering tangential sintering\npair_coeff * *\nfix integrate all nve/sphere\n"
                   "timestep -1\nrun 1\n")
# A per-type-pair property of another size than the atom types (copper.in's 1x1 matrices with 2 types) names
# both sizes (it had been called "another shape than per atom type pair (found as a matrix)").
two_sphere_refusal(matrix_size
                   "property boundaryDiffusivity is a 1x1 matrix, but there are 2 atom types: it needs one value per pair of types, 'fix ID all property/global boundaryDiffusivity peratomtypepair 2 V11 V12 ... V22' \\(4 values, symmetric\\)"
                   2 2
                   "pair_style gran model sintering tangential sintering\npair_coeff * *\nfix integrate all nve/sphere\n"
                   "timestep 1\nrun 1\n")
# fix sinter/adapt with another granular pair style (it had timed hertz contacts as sintering necks).
two_sphere_refusal(adapt_other_pair "Fix sinter/adapt \\(id adapt\\): needs pair_style gran model sintering" 1 1
                   "fix m9 all property/global youngsModulus peratomtype 1e9\nfix m10 all property/global poissonsRatio peratomtype 0.3\n"
                   "fix m11 all property/global coefficientRestitution peratomtypepair 1 0.5\n"
                   "fix m12 all property/global coefficientFriction peratomtypepair 1 0.5\n"
                   "pair_style gran model hertz tangential history\npair_coeff * *\nfix integrate all nve/sphere\n"
                   "fix adapt all sinter/adapt neckChange 0.01 dtMin 1e-3 dtMax 1e4\ntimestep 1e-3\nrun 1\n")
refusal_test(overlap_beyond_radius "the overlap of the contact of atom 1 with atom 2 is h = 2.64e-05 m, as large as the radius 2.2e-05 m of the smaller sphere"
             -var h0 1.2)

# maxIterations beyond an int is named with its range (LIGGGHTS' inumeric had wrapped it to a negative
# count: "must be at least 1"); a step still too long after retry's 30 halvings says so, without
# recommending 'retry yes'.
refusal_test(max_iterations_overflow "maxIterations = 10000000000 is not a whole number in \\[1, 2147483647\\]"
             -var integrator quasistatic -var cgMaxIterations 10000000000)
refusal_test(retry_exhausted "would move by [0-9.e+-]+ radii in one step \\(dt = [0-9.e+-]+ s, after 30 halvings with 'retry yes'\\), more than maxDisplacement = 1e-300"
             -var integrator quasistatic -var maxDisplacement 1e-300 -var retry yes)
# A property of the wrong shape is named as such (it had been reported as missing; massScaling, optional,
# had been ignored).
file(WRITE ${OVERRIDES}/mass_scaling_shape.in
     "unfix sinterMassScaling\nfix sinterMassScaling2 all property/global massScaling peratomtypepair 1 1e12\n")
refusal_test(mass_scaling_shape "property massScaling has another shape than a scalar: 'fix ID all property/global massScaling scalar VALUE'"
             -var overrides ${OVERRIDES}/mass_scaling_shape.in)
file(WRITE ${OVERRIDES}/dihedral_shape.in
     "unfix sinterDihedral\nfix sinterDihedral all property/global dihedralAngle scalar 146\n")
refusal_test(dihedral_shape "property dihedralAngle has another shape than per atom type pair: .* \\(found as a scalar\\)"
             -var overrides ${OVERRIDES}/dihedral_shape.in)
# Two fix sinter/adapt would both set the time step; one on a group other than all is refused too (the time
# step is the whole system's). Both had been accepted.
file(WRITE ${OVERRIDES}/two_adapt.in "fix adapt2 all sinter/adapt neckChange 0.01 dtMin 1e-3 dtMax 1e4\n")
refusal_test(two_adapt "a second fix sinter/adapt \\('adapt'\\) would set the time step too: keep one"
             -var integrator quasistatic -var timestepping adaptive -var tend 1e3 -var overrides ${OVERRIDES}/two_adapt.in)
file(WRITE ${OVERRIDES}/adapt_group.in "group first id 1\nfix adapt2 first sinter/adapt neckChange 0.01 dtMin 1e-3 dtMax 1e4\n")
refusal_test(adapt_group "sinter/adapt .*must be applied to group all \\(the time step is the whole system's\\)"
             -var integrator quasistatic -var overrides ${OVERRIDES}/adapt_group.in)
# fix sinter/adapt bounds the first step of a run too, before the set-up's force pass: the script's
# timestep 1e6 s becomes dtMax (it had been taken: the solve stopped at once with atom 1 moving 0.16 radii,
# and with nve/sphere the set-up's forces stopped the run). A timestep below dtMin gives the same run as one
# at dtMin (its set-up forces had used the script's step: h jumped to 0.53 R* in the first step).
set(ADAPT_CASE "-in ${CASES}/two_spheres/in.two_spheres -log none -echo none -var cases ${CASES} -var timestepping adaptive")
string(JOIN " " TWO_SPHERES_TEXT ${TWO_SPHERES})
add_test(NAME adapt.first_step_bounded
         COMMAND bash -c "mkdir -p '${WORK}/adapt_first_step' && cd '${WORK}/adapt_first_step' && for integrator in quasistatic implicit; do $<TARGET_FILE:liggghts-sinter> ${ADAPT_CASE} -var integrator $integrator -var dt 1e6 -var dtMax 0.5 -var tend 10 -var out t.csv > run.out 2>&1 && sed -n 2p t.csv | cut -d, -f1 || tail -3 run.out; done; for dt in 1e-4 0.5; do $<TARGET_FILE:liggghts-sinter> ${ADAPT_CASE} -var integrator implicit -var dt $dt -var dtMin 0.5 -var dtMax 0.5 -var tend 5 -var out t_$dt.csv > run_$dt.out 2>&1 || tail -3 run_$dt.out; done; cmp t_1e-4.csv t_0.5.csv && echo same")
set_tests_properties(adapt.first_step_bounded PROPERTIES LABELS liggghts PASS_REGULAR_EXPRESSION "^0.5\n0.5\nsame\n$")
# A fix whose ID is a model keyword is not taken for one (the settings follow the model words).
file(WRITE ${OVERRIDES}/keyword_as_fix_id.in
     "fix maxOverlapChange all wall/gran model sintering tangential sintering primitive type 1 zplane -1e-3 maxOverlapChange 0.5\n")
add_test(NAME run.keyword_as_fix_id COMMAND bash -c "mkdir -p '${WORK}/keyword_as_fix_id' && cd '${WORK}/keyword_as_fix_id' && $<TARGET_FILE:liggghts-sinter> ${TWO_SPHERES_TEXT} -var overrides ${OVERRIDES}/keyword_as_fix_id.in > run.out 2>&1; echo \"status $?\"")
set_tests_properties(run.keyword_as_fix_id PROPERTIES LABELS liggghts PASS_REGULAR_EXPRESSION "^status 0\n$")
# With a gap (h0 < 0) the neck radius column is 0, not -0.
add_test(NAME two_spheres.gap_neck_zero COMMAND bash -c "mkdir -p '${WORK}/gap' && cd '${WORK}/gap' && $<TARGET_FILE:liggghts-sinter> ${TWO_SPHERES_TEXT} -var h0 -0.01 -var un0 1e-9 > gap.out 2>&1 && awk -F, 'NR > 1 && $2 < 0 { n++; if ($3 != \"0\") bad++ } END { print n, \"gap rows,\", bad + 0, \"with a != 0\" }' two_spheres.csv")
set_tests_properties(two_spheres.gap_neck_zero PROPERTIES LABELS liggghts PASS_REGULAR_EXPRESSION "^[1-9][0-9]* gap rows, 0 with a != 0\n$")

# 1000 spheres in contact, 100 steps: 1 vs 2 MPI ranks, the plugin, and restarts.
add_executable(compare_dumps compare_dumps.cpp)
target_compile_options(compare_dumps PRIVATE ${SINTER_WARNINGS})
function(lattice_test name mode)
  add_test(NAME lattice.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lattice_test.sh ${mode} ${WORK}/lattice_${name} $<TARGET_FILE:liggghts-sinter>
                   $<TARGET_FILE:liggghts_sintering> $<TARGET_FILE:compare_dumps> ${CMAKE_CURRENT_SOURCE_DIR} ${CASES} ${ARGN})
  set_tests_properties(lattice.${name} PROPERTIES LABELS liggghts PROCESSORS 2)
endfunction()
lattice_test(mpi_implicit mpi)
lattice_test(mpi_explicit mpi -var integrator explicit -var beta 1e18)
# fix sinter/adapt with fix nve/sphere: the neck rates of contacts with ghost atoms had used the ghosts'
# half-step velocities against the owners' full-step ones, so 2 ranks chose other time steps (positions
# 5e-4 apart after 100 steps).
lattice_test(mpi_adapt mpi -var dt 0.1 -var extra ${CMAKE_CURRENT_SOURCE_DIR}/lattice_adapt.in)
lattice_test(quasistatic_ranks solver -var integrator quasistatic -var beta 1e12 -var dt 1 -var nsteps 10)
lattice_test(quasistatic_wall_ranks walls -var integrator quasistatic -var beta 1e12 -var dt 1 -var nsteps 10
             -var extra ${CMAKE_CURRENT_SOURCE_DIR}/lattice_wall.in)
lattice_test(quasistatic_retry_ranks solver -var integrator quasistatic -var beta 1 -var dt 10 -var eta 0 -var nsteps 10
             -var maxDisplacement 1e-4 -var retry yes)
lattice_test(quasistatic_massless_tangential_off solver -var integrator quasistatic -var beta 1 -var dt 10 -var eta 0 -var nsteps 40)
lattice_test(quasistatic_rigid_motion rigid -var integrator quasistatic -var beta 1 -var dt 10 -var eta 0 -var nsteps 20
             -var drift 1e-8 -var spin 2e-5)
lattice_test(plugin_implicit plugin)
lattice_test(plugin_explicit plugin -var integrator explicit -var beta 1e18)
lattice_test(restart_implicit restart)
lattice_test(restart_explicit restart -var integrator explicit -var beta 1e18)

# Bad arguments of the sintering fixes.
foreach(pair "adapt_tolerance;fix bad all sinter/adapt neckChange 0 dtMin 1 dtMax 10;neckChange = 0 is outside the accepted range \\(0, 1\\)"
        "adapt_bounds;fix bad all sinter/adapt neckChange 0.01 dtMin 10 dtMax 1;dtMin = 10 s exceeds dtMax = 1 s"
        "adapt_missing;fix bad all sinter/adapt neckChange 0.01;needs neckChange, dtMin and dtMax"
        "implicit_tolerance;fix bad all sinter/implicit tolerance 2;tolerance = 2 is outside the accepted range \\(0, 1\\)"
        "implicit_preconditioner;fix bad all sinter/implicit preconditioner ilu;preconditioner = ilu is not one of mass, jacobi"
        "implicit_retry;fix bad all sinter/implicit retry maybe;retry = maybe is not one of yes, no"
        "implicit_neck_averaging;fix bad all sinter/implicit neckAveraging 1;neckAveraging = 1 is not one of yes, no"
        "implicit_max_displacement;fix bad all sinter/implicit maxDisplacement -1;maxDisplacement = -1 is outside the accepted range \\[0, inf\\)"
        "implicit_group;group one id 1\nfix bad one sinter/implicit;must be applied to group all"
        # Text for a number (LIGGGHTS' force->numeric had stopped naming neither the keyword nor the value).
        "adapt_text;fix bad all sinter/adapt neckChange abc dtMin 1 dtMax 10;neckChange = abc is not a number in the accepted range \\(0, 1\\)"
        "implicit_tolerance_text;fix bad all sinter/implicit tolerance 1e-8x;tolerance = 1e-8x is not a number in the accepted range \\(0, 1\\)"
        "implicit_displacement_text;fix bad all sinter/implicit maxDisplacement nan;maxDisplacement = nan is not a number in the accepted range \\[0, inf\\)")
  list(GET pair 0 name)
  list(GET pair 1 line)
  list(GET pair 2 pattern)
  file(WRITE ${OVERRIDES}/fix_${name}.in "${line}\n")
  refusal_test(fix_${name} "${pattern}" -var overrides ${OVERRIDES}/fix_${name}.in)
endforeach()
add_test(NAME refuse.fix_implicit_with_nve COMMAND ${EXPECT} ${WORK}/refuse_fix_implicit_with_nve
         "replaces time integration. remove fix integrate \\(nve/sphere\\)" $<TARGET_FILE:liggghts-sinter> ${TWO_SPHERES}
         -var overrides ${OVERRIDES}/fix_extra_implicit.in)
file(WRITE ${OVERRIDES}/fix_extra_implicit.in "fix extra all sinter/implicit\n")
set_tests_properties(refuse.fix_implicit_with_nve PROPERTIES LABELS liggghts)
