# Unit tests: GoogleTest under CTest, one executable per test file, mirroring lib/.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(lookahead_test_utilities
  test_utilities/analytic_systems.cc
  test_utilities/discrete_lti_flow.cc
)
target_include_directories(lookahead_test_utilities PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lookahead_test_utilities PUBLIC lookahead::lookahead GTest::gtest)
lookahead_set_warnings(lookahead_test_utilities)

# lookahead_add_test(<source without .cc> LABELS <labels...>)
function(lookahead_add_test source)
  cmake_parse_arguments(ARG "" "" "LABELS" ${ARGN})
  get_filename_component(test_name ${source} NAME)
  add_executable(${test_name} ${source}.cc)
  target_link_libraries(${test_name} PRIVATE lookahead_test_utilities GTest::gtest_main)
  lookahead_set_warnings(${test_name})
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 TEST_LIST ${test_name}_TESTS)
  # Labels are set after discovery: gtest_discover_tests's PROPERTIES splits a list value.
  set(label_script ${CMAKE_CURRENT_BINARY_DIR}/${test_name}_labels.cmake)
  file(WRITE ${label_script}
       "set_tests_properties(\${${test_name}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_script})
endfunction()

lookahead_add_test(core/validation_test LABELS unit)
lookahead_add_test(systems/finite_difference_jacobian_test LABELS unit)
lookahead_add_test(systems/lti_plant_test LABELS unit)
lookahead_add_test(systems/inverted_pendulum_plant_test LABELS unit)
lookahead_add_test(systems/unicycle_point_ahead_plant_test LABELS unit)
lookahead_add_test(systems/memoryless_plant_test LABELS unit)
lookahead_add_test(integrators/fixed_step_grid_test LABELS unit)
lookahead_add_test(integrators/euler_integrator_test LABELS unit sensitivity)
lookahead_add_test(integrators/runge_kutta4_integrator_test LABELS unit sensitivity)
lookahead_add_test(integrators/fixed_step_kernels_test LABELS unit sensitivity)
lookahead_add_test(integrators/integrator_config_test LABELS unit)
lookahead_add_test(integrators/integrator_contract_test LABELS unit)
lookahead_add_test(integrators/integrator_lti_accuracy_test LABELS unit sensitivity)
lookahead_add_test(integrators/convergence_order_test LABELS unit sensitivity)
lookahead_add_test(integrators/sensitivity_finite_difference_test LABELS unit sensitivity)
lookahead_add_test(integrators/cvodes_integrator_test LABELS unit sensitivity)
lookahead_add_test(integrators/odeint_integrator_test LABELS unit sensitivity)
lookahead_add_test(analysis/lti_closed_form_test LABELS unit)
lookahead_add_test(analysis/position_example_test LABELS unit)
lookahead_add_test(analysis/equilibrium_test LABELS unit)
lookahead_add_test(analysis/closed_loop_jacobian_test LABELS unit)
lookahead_add_test(analysis/discrete_step_jacobian_test LABELS unit)
lookahead_add_test(analysis/spectral_test LABELS unit)
lookahead_add_test(analysis/boundary_search_test LABELS unit)
lookahead_add_test(analysis/case_boundary_test LABELS unit)
lookahead_add_test(analysis/stability_map_test LABELS unit)
lookahead_add_test(analysis/envelope_growth_rate_test LABELS unit)
lookahead_add_test(analysis/line_fit_test LABELS unit)
lookahead_add_test(analysis/lookahead_comparison_test LABELS unit sensitivity)
lookahead_add_test(analysis/closed_loop_stability_test LABELS unit)
lookahead_add_test(prediction/predictor_test LABELS unit sensitivity)
lookahead_add_test(control/reference_test LABELS unit)
lookahead_add_test(control/gain_schedule_test LABELS unit)
lookahead_add_test(control/newton_flow_controller_test LABELS unit)
lookahead_add_test(control/memoryless_newton_test LABELS unit)
lookahead_add_test(simulation/closed_loop_simulator_test LABELS unit)
lookahead_add_test(simulation/metrics_test LABELS unit)
lookahead_add_test(simulation/memoryless_experiment_test LABELS unit)
lookahead_add_test(simulation/platoon_test LABELS unit)
# Counts every malloc to prove the hot paths allocate nothing; it replaces malloc, which a
# sanitizer's allocator owns, so it is left out of the sanitizer build.
if(NOT LOOKAHEAD_SANITIZE)
  lookahead_add_test(performance/allocation_test LABELS unit)
endif()
lookahead_add_test(io/atomic_file_test LABELS unit)
lookahead_add_test(io/staged_directory_test LABELS unit)
lookahead_add_test(io/csv_table_test LABELS unit)
lookahead_add_test(io/json_summary_test LABELS unit)
lookahead_add_test(io/gnuplot_figure_test LABELS unit)
if(TARGET lookahead_study_common)
  lookahead_add_test(studies/study_options_test LABELS unit)
  lookahead_add_test(studies/progress_reporter_test LABELS unit)
  target_link_libraries(study_options_test PRIVATE lookahead_study_common)
  target_link_libraries(progress_reporter_test PRIVATE lookahead_study_common)
  lookahead_add_test(studies/paper_report_test LABELS unit)
  target_link_libraries(paper_report_test PRIVATE lookahead_study_common)
  lookahead_add_test(performance/pendulum_sine_benchmark_case_test LABELS unit)
  target_link_libraries(pendulum_sine_benchmark_case_test PRIVATE lookahead_study_common)
endif()

# Seeded property tests over random plants.
lookahead_add_test(property/random_lti_property_test LABELS unit property)
lookahead_add_test(property/random_memoryless_property_test LABELS unit property)

if(LOOKAHEAD_BUILD_STUDIES)
  # Study smoke tests: each study in --quick mode, its key numbers against data/golden/<study>.json.
  add_executable(check_golden studies/check_golden.cc)
  target_link_libraries(check_golden PRIVATE nlohmann_json::nlohmann_json)
  lookahead_set_warnings(check_golden)

  # lookahead_add_study_test(<study>): runs `<study> --quick --out <build>/study-tests/<study>` and
  # compares its summary.json with data/golden/<study>.json.
  function(lookahead_add_study_test study)
    set(out ${CMAKE_BINARY_DIR}/study-tests/${study})
    add_test(NAME study.${study}.quick
             COMMAND sh -c "mkdir -p '${CMAKE_BINARY_DIR}/study-tests' && rm -rf '${out}' && '$<TARGET_FILE:${study}>' --quick --out '${out}' > '${out}.stdout' && '$<TARGET_FILE:check_golden>' '${out}/summary.json' '${PROJECT_SOURCE_DIR}/data/golden/${study}.json'")
    set_tests_properties(study.${study}.quick PROPERTIES LABELS study TIMEOUT 600)
  endfunction()

  lookahead_add_study_test(platoon)
  lookahead_add_study_test(memoryless)
  lookahead_add_study_test(integrator_comparison)
  # integrator_comparison fails (exit 1) but still writes summary.json when its pendulum
  # references disagree beyond the required agreement (forced here with a limit of 1e-20).
  add_test(NAME study.integrator_comparison.reference_disagreement
           COMMAND sh -c "mkdir -p '${CMAKE_BINARY_DIR}/study-tests' && out='${CMAKE_BINARY_DIR}/study-tests/integrator_comparison_fail' && rm -rf \"$out\" && '$<TARGET_FILE:integrator_comparison>' --quick --reference-agreement 1e-20 --out \"$out\" > /dev/null 2> \"$out.stderr\"; status=$?; test $status -eq 1 && grep -q 'references disagree' \"$out.stderr\" && grep -q '\"references_agree\": false' \"$out/summary.json\"")
  set_tests_properties(study.integrator_comparison.reference_disagreement PROPERTIES LABELS study TIMEOUT 600)
  lookahead_add_study_test(position_ramp)
  lookahead_add_study_test(position_sine)
  lookahead_add_study_test(pendulum_constant)
  lookahead_add_study_test(pendulum_sine)
  # The driver on every study but performance in --quick mode: it must write a report with their
  # figures and the paper's values beside ours, and it fails when a paper row matches nothing.
  add_test(NAME study.run_all.quick
           COMMAND sh -c "rm -rf '${CMAKE_BINARY_DIR}/study-tests/run_all' && '$<TARGET_FILE:run_all>' --quick --out '${CMAKE_BINARY_DIR}/study-tests/run_all' && grep -q 'pendulum_sine/pendulum_sine.png' '${CMAKE_BINARY_DIR}/study-tests/run_all/REPORT.md' && grep -q 'difference (ours - paper)' '${CMAKE_BINARY_DIR}/study-tests/run_all/REPORT.md'")
  set_tests_properties(study.run_all.quick PROPERTIES LABELS study TIMEOUT 600)
  lookahead_add_study_test(stability_boundary)
  # The study executables against issue 13's bad inputs, interrupted and concurrent runs.
  add_test(NAME study.contract
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/studies/study_contract_test.sh
                   $<TARGET_FILE_DIR:pendulum_sine> ${CMAKE_BINARY_DIR}/study-tests/contract)
  set_tests_properties(study.contract PROPERTIES LABELS study TIMEOUT 600)
  if(TARGET performance)
    lookahead_add_study_test(performance)
  endif()
endif()
