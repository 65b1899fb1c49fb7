# Case tests: a reduced System-1 case (150 spheres) packed and sintered end to end (tests/cases/reduced_case.sh).
set(_post "")
if(TARGET sinter-post)
  set(_post $<TARGET_FILE:sinter-post>)
endif()
add_test(NAME cases_reduced_system1
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reduced_case.sh $<TARGET_FILE:liggghts-sinter>
          ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_BINARY_DIR}/reduced_system1 ${_post})
set_tests_properties(cases_reduced_system1 PROPERTIES LABELS cases TIMEOUT 300)
# The figure sweep in its small mode (massless regime with the adaptive step, mean over packings).
if(TARGET sinter-post)
  add_test(NAME cases_sweep_quick
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_quick.sh $<TARGET_FILE:liggghts-sinter> $<TARGET_FILE:sinter-post>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_quick)
  set_tests_properties(cases_sweep_quick PROPERTIES LABELS cases TIMEOUT 300)
endif()
# The same case on 1 and 2 MPI ranks: equal densification curves and sinter-post measures.
add_test(NAME cases_ranks_system1
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ranks_case.sh $<TARGET_FILE:liggghts-sinter>
          ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_BINARY_DIR}/ranks_system1 ${_post})
set_tests_properties(cases_ranks_system1 PROPERTIES LABELS cases TIMEOUT 300 PROCESSORS 2)
# Bad settings of the case files stop before the packing, with messages naming them.
add_test(NAME cases_refuse_settings
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/refuse_settings.sh $<TARGET_FILE:liggghts-sinter> ${PROJECT_SOURCE_DIR}/cases
          ${CMAKE_CURRENT_BINARY_DIR}/refuse_settings)
set_tests_properties(cases_refuse_settings PROPERTIES LABELS cases TIMEOUT 120)
# scripts/run_case.sh: refusals that keep the user's files, -var precedence over --quick, frame times
# between the checks, clearing only its own outputs (two 60-sphere runs, seconds).
if(TARGET sinter-post)
  add_test(NAME cases_run_case_script
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_case_script.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:liggghts-sinter>
            $<TARGET_FILE:sinter-post> ${CMAKE_CURRENT_BINARY_DIR}/run_case_script)
  set_tests_properties(cases_run_case_script PROPERTIES LABELS cases TIMEOUT 120)
endif()
# scripts/logged_times.sh: logged times in, swapped arguments refused.
add_test(NAME cases_logged_times
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/logged_times_test.sh ${PROJECT_SOURCE_DIR}/scripts/logged_times.sh
          ${CMAKE_CURRENT_BINARY_DIR}/logged_times)
set_tests_properties(cases_logged_times PROPERTIES LABELS cases)
# scripts/sweep.sh with stand-in LIGGGHTS and sinter-post scripts: bad arguments and results directories
# refused, failed post-processing / runs / packings reported (exit 1) and left out of figures and means,
# the redo of a run that lost spheres, --no-retry names, the lock, SIGTERM (seconds).
add_test(NAME cases_sweep_errors
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_errors.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sweep_errors)
set_tests_properties(cases_sweep_errors PROPERTIES LABELS cases TIMEOUT 60)
# The benchmark drivers (bench/liggghts/run.sh, bench/trade/two_spheres.sh and system1.sh,
# bench/postprocess/run.sh) with stand-in programs: bad options refused (exit 2), failed, killed and silent
# runs reported (exit 1) and left out of the tables, no earlier run's results or partial series reused,
# relative and spaced paths (seconds).
add_test(NAME cases_bench_errors
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_errors.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bench_errors)
set_tests_properties(cases_bench_errors PROPERTIES LABELS cases TIMEOUT 60)
