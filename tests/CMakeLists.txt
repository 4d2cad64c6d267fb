# Unit tests: GoogleTest under CTest, mirroring lib/. The test files of one area with the same
# labels are linked into one executable (<area>_<labels>_tests, e.g. integrators_unit_tests):
# 18 executables instead of 48 to link and list, sharing one precompiled header; CTest still
# sees every test by its GoogleTest name.
find_package(GTest REQUIRED)
find_package(Python3 COMPONENTS Interpreter)
include(GoogleTest)

add_library(lookahead_test_utilities
  test_utilities/analytic_systems.cc
  test_utilities/discrete_lti_flow.cc
  test_utilities/duffing_case.cc
  test_utilities/duffing_plant.cc
  test_utilities/expect_invalid_argument.cc
  test_utilities/extended_lti_closed_form.cc
  test_utilities/singular_values.cc
  test_utilities/c_program.cc
)
target_include_directories(lookahead_test_utilities PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lookahead_test_utilities PUBLIC lookahead::lookahead GTest::gtest)
lookahead_set_warnings(lookahead_test_utilities)
# The C compiler CMake found (lib/CMakeLists.txt, LOOKAHEAD_C_COMPILER) compiles the C a test
# generates (test_utilities/c_program.h).
set_source_files_properties(test_utilities/c_program.cc PROPERTIES
  COMPILE_DEFINITIONS "LOOKAHEAD_TEST_C_COMPILER=\"${LOOKAHEAD_C_COMPILER}\""
  SKIP_PRECOMPILE_HEADERS ON)
# Test code compiles at -Og in Release: it checks the library (built at -O3) and spends little
# time in its own code (the suite's test times do not change). -O1 compiled the two largest test
# files in 24 % less CPU than -O3 (10.3 s against 13.6 s); -Og compiles three test batches in
# 7-31 % less than -O1 (two alternating rounds), where for the study drivers and the Python
# bindings it makes no difference (they stay at -O1). -O0 is slower than both: nothing inlines
# Eigen's expression templates. Every target reusing the precompiled header must have the same
# flags.
function(lookahead_test_optimization target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-Og>)
endfunction()
lookahead_test_optimization(lookahead_test_utilities)
# GoogleTest and Eigen precompiled once and reused by every test executable: measured, the 44
# test files compiled in 332 s of CPU instead of 535 s (the header itself takes 11 s).
if(LOOKAHEAD_PRECOMPILED_HEADERS)
  target_precompile_headers(lookahead_test_utilities PRIVATE
    <gtest/gtest.h> <Eigen/Dense> <algorithm> <cmath> <functional> <limits> <memory> <random>
    <stdexcept> <string> <vector>)
endif()

# lookahead_add_test(<area>/<name> LABELS <labels...> [LINK <targets...>] [STANDALONE]):
# tests/<area>/<name>.cc joins the executable of its area and labels (created at the end of
# this directory), linked with the LINK targets. STANDALONE: an executable of its own, named
# <name> (for a test that must not share a process, e.g. one that replaces malloc).
function(lookahead_add_test source)
  cmake_parse_arguments(ARG "STANDALONE" "" "LABELS;LINK;SOURCES" ${ARGN})
  if(ARG_STANDALONE)
    get_filename_component(group ${source} NAME)
  else()
    get_filename_component(area ${source} DIRECTORY)
    list(JOIN ARG_LABELS "_" label_key)
    set(group ${area}_${label_key}_tests)
  endif()
  get_property(groups GLOBAL PROPERTY LOOKAHEAD_TEST_GROUPS)
  if(NOT group IN_LIST groups)
    set_property(GLOBAL APPEND PROPERTY LOOKAHEAD_TEST_GROUPS ${group})
    set_property(GLOBAL PROPERTY LOOKAHEAD_TEST_GROUP_${group}_LABELS "${ARG_LABELS}")
  endif()
  set_property(GLOBAL APPEND PROPERTY LOOKAHEAD_TEST_GROUP_${group}_SOURCES
               ${CMAKE_CURRENT_SOURCE_DIR}/${source}.cc)
  # Extra sources (tests/ relative, without .cc), e.g. test_utilities/allocation_counter: each
  # compiled on its own, outside the unity batches (the allocation counter replaces malloc).
  foreach(extra IN LISTS ARG_SOURCES)
    set_property(GLOBAL APPEND PROPERTY LOOKAHEAD_TEST_GROUP_${group}_EXTRA_SOURCES
                 ${CMAKE_CURRENT_SOURCE_DIR}/${extra}.cc)
  endforeach()
  set_property(GLOBAL APPEND PROPERTY LOOKAHEAD_TEST_GROUP_${group}_LINK ${ARG_LINK})
endfunction()

# One executable per group, its tests discovered with the group's labels.
function(lookahead_create_test_executables)
  get_property(groups GLOBAL PROPERTY LOOKAHEAD_TEST_GROUPS)
  set(unity_groups "")
  foreach(group IN LISTS groups)
    get_property(sources GLOBAL PROPERTY LOOKAHEAD_TEST_GROUP_${group}_SOURCES)
    string(APPEND unity_groups "${group} ${sources}\n")
    get_property(labels GLOBAL PROPERTY LOOKAHEAD_TEST_GROUP_${group}_LABELS)
    get_property(link GLOBAL PROPERTY LOOKAHEAD_TEST_GROUP_${group}_LINK)
    get_property(extra_sources GLOBAL PROPERTY LOOKAHEAD_TEST_GROUP_${group}_EXTRA_SOURCES)
    add_executable(${group} ${sources} ${extra_sources})
    set_source_files_properties(${extra_sources} TARGET_DIRECTORY ${group}
                                PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    if(LOOKAHEAD_SANITIZE)
      target_sources(${group} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test_utilities/leak_suppressions.cc)
    endif()
    target_link_libraries(${group} PRIVATE lookahead_test_utilities GTest::gtest_main ${link})
    lookahead_set_warnings(${group})
    lookahead_test_optimization(${group})
    # Unity build: a group's files compile in batches, so the Eigen and GoogleTest
    # instantiations they share are generated once per batch. File-scope names in a test's
    # anonymous namespace must therefore be unique within its group; shared helpers live in
    # test_utilities/.
    set_target_properties(${group} PROPERTIES UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD}
                                              UNITY_BUILD_BATCH_SIZE 8)
    if(LOOKAHEAD_PRECOMPILED_HEADERS)
      target_precompile_headers(${group} REUSE_FROM lookahead_test_utilities)
    endif()
    gtest_discover_tests(${group} DISCOVERY_TIMEOUT 60 TEST_LIST ${group}_TESTS)
    # Labels are set after discovery: gtest_discover_tests's PROPERTIES splits a list value.
    set(label_script ${CMAKE_CURRENT_BINARY_DIR}/${group}_labels.cmake)
    file(WRITE ${label_script}
         "set_tests_properties(\${${group}_TESTS} PROPERTIES LABELS \"${labels}\")\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_script})
  endforeach()
  # The unity builds' guard: no file-scope name of one file is used by another file of the
  # same executable or library (tests/unity_name_clashes.py says why).
  get_property(library_groups GLOBAL PROPERTY LOOKAHEAD_UNITY_GROUPS)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/unity_groups.txt "${unity_groups}${library_groups}")
  if(Python3_Interpreter_FOUND)
    add_test(NAME tests.unity_name_clashes
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/unity_name_clashes.py
                     ${CMAKE_CURRENT_BINARY_DIR}/unity_groups.txt)
    set_tests_properties(tests.unity_name_clashes PROPERTIES LABELS unit)
    # The include graph of lib/ against the layers of lib/cmake/layers.txt (also checked when
    # lookahead_core builds).
    add_test(NAME tests.layers
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.py
                     ${PROJECT_SOURCE_DIR}/lib)
    set_tests_properties(tests.layers PROPERTIES LABELS "unit;layers")
  endif()
endfunction()
# Deferred to the end of this directory, so a lookahead_add_test line may go anywhere below.
cmake_language(DEFER CALL lookahead_create_test_executables)

lookahead_add_test(core/interruption_test LABELS unit)
lookahead_add_test(core/validation_test LABELS unit)
lookahead_add_test(systems/finite_difference_jacobian_test LABELS unit)
lookahead_add_test(systems/lti_plant_test LABELS unit)
lookahead_add_test(systems/inverted_pendulum_plant_test LABELS unit)
lookahead_add_test(systems/unicycle_point_ahead_plant_test LABELS unit)
lookahead_add_test(systems/memoryless_plant_test LABELS unit)
lookahead_add_test(systems/quadrotor_plant_test LABELS unit)
lookahead_add_test(systems/extended_precision_model_test LABELS unit)
lookahead_add_test(kernels/fixed_step_grid_test LABELS unit)
lookahead_add_test(integrators/euler_integrator_test LABELS unit sensitivity)
lookahead_add_test(integrators/runge_kutta4_integrator_test LABELS unit sensitivity)
lookahead_add_test(kernels/fixed_step_kernels_test LABELS unit sensitivity)
lookahead_add_test(integrators/integrator_config_test LABELS unit)
lookahead_add_test(integrators/integrator_registry_test LABELS unit)
lookahead_add_test(integrators/integrator_contract_test LABELS unit)
lookahead_add_test(integrators/integrator_lti_accuracy_test LABELS unit sensitivity)
lookahead_add_test(integrators/convergence_order_test LABELS unit sensitivity)
lookahead_add_test(integrators/sensitivity_finite_difference_test LABELS unit sensitivity)
lookahead_add_test(integrators/cvodes_integrator_test LABELS unit sensitivity)
lookahead_add_test(integrators/odeint_integrator_test LABELS unit sensitivity)
lookahead_add_test(integrators/reference_mp_integrator_test LABELS unit sensitivity)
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
lookahead_add_test(analysis/leading_order_fit_test LABELS unit)
lookahead_add_test(analysis/lookahead_comparison_test LABELS unit sensitivity)
lookahead_add_test(analysis/comparison_point_test LABELS unit)
lookahead_add_test(analysis/reference_mp_prediction_test LABELS unit sensitivity)
lookahead_add_test(analysis/tolerance_proportionality_test LABELS unit sensitivity)
lookahead_add_test(analysis/closed_loop_stability_test LABELS unit)
lookahead_add_test(analysis/closed_loop_rest_test LABELS unit)
lookahead_add_test(analysis/sampled_loop_rest_test LABELS unit sensitivity)
lookahead_add_test(analysis/tracking_lyapunov_test LABELS unit sensitivity)
lookahead_add_test(analysis/tracking_boundary_test LABELS unit sensitivity)
lookahead_add_test(prediction/predictor_test LABELS unit sensitivity)
lookahead_add_test(control/reference_test LABELS unit)
lookahead_add_test(control/gain_schedule_test LABELS unit)
lookahead_add_test(control/newton_flow_controller_test LABELS unit)
lookahead_add_test(control/memoryless_newton_test LABELS unit)
lookahead_add_test(control/control_law_test LABELS unit)
lookahead_add_test(control/newton_step_test LABELS unit)
lookahead_add_test(control/input_limits_test LABELS unit)
lookahead_add_test(control/input_norm_constraint_test LABELS unit)
lookahead_add_test(control/halfspace_projection_test LABELS unit)
lookahead_add_test(control/integral_barrier_filter_test LABELS unit)
lookahead_add_test(simulation/closed_loop_simulator_test LABELS unit)
lookahead_add_test(simulation/metrics_test LABELS unit)
lookahead_add_test(simulation/memoryless_experiment_test LABELS unit)
lookahead_add_test(simulation/platoon_test LABELS unit)
lookahead_add_test(simulation/measurement_noise_test LABELS unit)
lookahead_add_test(simulation/loop_imperfections_test LABELS unit)
lookahead_add_test(simulation/step_compute_statistics_test LABELS unit)
lookahead_add_test(simulation/tracking_rmse_test LABELS unit)
lookahead_add_test(simulation/quadrotor_path_case_test LABELS unit)
lookahead_add_test(simulation/closed_loop_case_test LABELS unit)
lookahead_add_test(simulation/validate_closed_loop_case_test LABELS unit)
lookahead_add_test(simulation/case_settings_test LABELS unit)
lookahead_add_test(simulation/closed_loop_case_overrides_test LABELS unit)
lookahead_add_test(simulation/simulation_result_test LABELS unit)
# Counts every malloc to prove the hot paths allocate nothing; it replaces malloc, which a
# sanitizer's allocator owns, so it is left out of the sanitizer build.
if(NOT LOOKAHEAD_SANITIZE)
  lookahead_add_test(performance/allocation_test LABELS unit STANDALONE
                     SOURCES test_utilities/allocation_counter)
endif()
lookahead_add_test(io/atomic_file_test LABELS unit)
lookahead_add_test(io/staged_directory_test LABELS unit)
lookahead_add_test(io/output_listing_test LABELS unit)
lookahead_add_test(io/csv_table_test LABELS unit)
lookahead_add_test(io/json_summary_test LABELS unit)
lookahead_add_test(io/gnuplot_figure_test LABELS unit)
lookahead_add_test(io/file_name_slug_test LABELS unit)
lookahead_add_test(io/padded_axis_range_test LABELS unit)
lookahead_add_test(sweep/sweep_grid_test LABELS unit)
lookahead_add_test(sweep/sweep_row_test LABELS unit)
lookahead_add_test(sweep/sweep_table_test LABELS unit)
lookahead_add_test(sweep/sweep_checkpoint_test LABELS unit)
lookahead_add_test(sweep/sweep_runner_test LABELS unit)

# The sweep engine across processes: a driver sweeping a built-in pendulum case,
# run on 1 and 2 MPI ranks, 1 and 2 threads, killed and resumed; the outputs must be equal
# byte for byte. Each run takes a second or two.
add_executable(sweep_engine_driver sweep/sweep_engine_driver.cc)
target_link_libraries(sweep_engine_driver PRIVATE lookahead::lookahead)
if(TARGET lookahead_sweep_mpi)
  target_link_libraries(sweep_engine_driver PRIVATE lookahead_sweep_mpi)
  target_compile_definitions(sweep_engine_driver PRIVATE LOOKAHEAD_SWEEP_WITH_MPI)
endif()
lookahead_set_warnings(sweep_engine_driver)
lookahead_test_optimization(sweep_engine_driver)
set(sweep_test_script ${CMAKE_CURRENT_SOURCE_DIR}/sweep/sweep_engine_test.sh)
set(sweep_test_work ${CMAKE_BINARY_DIR}/sweep-tests)
add_test(NAME sweep.engine.threads
         COMMAND sh ${sweep_test_script} threads $<TARGET_FILE:sweep_engine_driver> ${sweep_test_work}/threads)
add_test(NAME sweep.engine.kill_resume
         COMMAND sh ${sweep_test_script} kill_resume $<TARGET_FILE:sweep_engine_driver> ${sweep_test_work}/kill_resume)
set_tests_properties(sweep.engine.threads sweep.engine.kill_resume PROPERTIES LABELS sweep TIMEOUT 120)
find_program(LOOKAHEAD_MPIEXEC NAMES mpirun mpiexec)
if(TARGET lookahead_sweep_mpi AND LOOKAHEAD_MPIEXEC)
  add_test(NAME sweep.engine.mpi_ranks
           COMMAND sh ${sweep_test_script} mpi_ranks $<TARGET_FILE:sweep_engine_driver> ${sweep_test_work}/mpi_ranks ${LOOKAHEAD_MPIEXEC})
  add_test(NAME sweep.engine.mpi_kill_resume
           COMMAND sh ${sweep_test_script} mpi_kill_resume $<TARGET_FILE:sweep_engine_driver> ${sweep_test_work}/mpi_kill_resume ${LOOKAHEAD_MPIEXEC})
  set_tests_properties(sweep.engine.mpi_ranks sweep.engine.mpi_kill_resume PROPERTIES LABELS sweep TIMEOUT 120)
endif()
if(TARGET lookahead_study_common)
  lookahead_add_test(studies/study_options_test LABELS unit LINK lookahead_study_common)
  lookahead_add_test(studies/child_jobs_test LABELS unit LINK lookahead_study_common)
  lookahead_add_test(studies/progress_reporter_test LABELS unit LINK lookahead_study_common)
  lookahead_add_test(studies/paper_report_test LABELS unit LINK lookahead_study_common)
  lookahead_add_test(performance/pendulum_sine_benchmark_case_test LABELS unit
                     LINK lookahead_benchmark_case)
endif()

# Expression plants and references (lookahead::expression), when that target is built.
if(TARGET lookahead_expression)
  lookahead_add_test(expression/expression_plant_test LABELS unit LINK lookahead::expression)
  lookahead_add_test(expression/extended_precision_tape_test LABELS unit sensitivity
                     LINK lookahead::expression)
  lookahead_add_test(expression/expression_reference_test LABELS unit LINK lookahead::expression)
  lookahead_add_test(prediction/second_order_sensitivities_test LABELS unit sensitivity
                     LINK lookahead::expression)
  lookahead_add_test(analysis/tracking_linearization_test LABELS unit sensitivity
                     LINK lookahead::expression)
  lookahead_add_test(analysis/floquet_multipliers_test LABELS unit sensitivity
                     LINK lookahead::expression)
  lookahead_add_test(expression/expression_error_test LABELS unit LINK lookahead::expression)
  lookahead_add_test(expression/builtin_expression_forms_test LABELS unit LINK lookahead::expression)
  if(NOT LOOKAHEAD_SANITIZE)  # replaces malloc, as performance/allocation_test
    lookahead_add_test(expression/expression_allocation_test LABELS unit STANDALONE
                       SOURCES test_utilities/allocation_counter
                       LINK lookahead::expression)
  endif()
  # Expression plants as C (lookahead::codegen): the emitted C compiled by the system's C
  # compiler and run against the tape.
  if(LOOKAHEAD_C_COMPILER)
    lookahead_add_test(codegen/plant_c_source_test LABELS unit LINK lookahead::codegen)
    # The generated controllers of the quadrotor flights against the library; the refusals.
    lookahead_add_test(codegen/controller_c_source_test LABELS codegen LINK lookahead::codegen)
    # The generated text is the same in every process: the helper prints the quadrotor's
    # controller and an unshipped expression plant's, three runs must be byte-identical.
    add_executable(generated_text_helper codegen/generated_text_helper.cc)
    target_link_libraries(generated_text_helper PRIVATE lookahead::codegen)
    lookahead_set_warnings(generated_text_helper)
    add_test(NAME codegen.same_text_in_every_process
             COMMAND ${CMAKE_COMMAND} -DHELPER=$<TARGET_FILE:generated_text_helper>
                     -DOUT=${CMAKE_BINARY_DIR}/codegen-same-text
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/codegen/same_text_test.cmake)
    set_tests_properties(codegen.same_text_in_every_process PROPERTIES LABELS codegen TIMEOUT 60)
    # The evaluator "compiled": against the tape, the cache, bad compilers and caches, two
    # threads and two processes.
    lookahead_add_test(expression/compiled_plant_test LABELS unit LINK lookahead::expression)
  endif()
endif()

# The NMPC baseline (lookahead::nmpc), when that target is built.
if(TARGET lookahead_nmpc)
  lookahead_add_test(nmpc/nmpc_options_test LABELS unit nmpc LINK lookahead::nmpc)
  lookahead_add_test(nmpc/multiple_shooting_problem_test LABELS unit nmpc LINK lookahead::nmpc)
  lookahead_add_test(nmpc/nmpc_controller_test LABELS unit nmpc LINK lookahead::nmpc)
  lookahead_add_test(nmpc/nmpc_exact_hessian_test LABELS unit nmpc LINK lookahead::nmpc)
  if(NOT LOOKAHEAD_SANITIZE)  # replaces malloc, as performance/allocation_test
    lookahead_add_test(nmpc/nmpc_hessian_allocation_test LABELS unit nmpc STANDALONE
                       SOURCES test_utilities/allocation_counter LINK lookahead::nmpc)
  endif()
  lookahead_add_test(nmpc/nmpc_compute_statistics_test LABELS unit nmpc LINK lookahead::nmpc)
  lookahead_add_test(nmpc/nmpc_closed_loop_test LABELS unit nmpc LINK lookahead::nmpc)
endif()

# Case files: the parser, when lookahead::cases is built; a case file over a grid.
if(TARGET lookahead_cases)
  lookahead_add_test(cases/case_file_test LABELS unit LINK lookahead_cases)
  lookahead_add_test(cases/nmpc_section_test LABELS unit LINK lookahead_cases)
  lookahead_add_test(sweep_cases/case_sweep_test LABELS sweep STANDALONE
                     LINK lookahead_sweep_cases)
  set_source_files_properties(sweep_cases/case_sweep_test.cc PROPERTIES COMPILE_DEFINITIONS
                              "LOOKAHEAD_CASES_DIR=\"${PROJECT_SOURCE_DIR}/data/cases\"")
endif()

# Seeded property tests over random plants.
lookahead_add_test(property/random_lti_property_test LABELS unit property)
lookahead_add_test(property/random_memoryless_property_test LABELS unit property)

if(LOOKAHEAD_BUILD_STUDIES)
  # Study smoke tests: each study in --quick mode, its key numbers against data/golden/<study>.json.
  add_executable(check_golden studies/check_golden.cc)
  target_link_libraries(check_golden PRIVATE nlohmann_json::nlohmann_json)
  lookahead_set_warnings(check_golden)
  lookahead_test_optimization(check_golden)

  # lookahead_add_study_test(<study>): runs `<study> --quick --out <build>/study-tests/<study>` and
  # compares its summary.json with data/golden/<study>.json.
  function(lookahead_add_study_test study)
    set(out ${CMAKE_BINARY_DIR}/study-tests/${study})
    add_test(NAME study.${study}.quick
             COMMAND sh -c "mkdir -p '${CMAKE_BINARY_DIR}/study-tests' && rm -rf '${out}' && '$<TARGET_FILE:${study}>' --quick --out '${out}' > '${out}.stdout' && '$<TARGET_FILE:check_golden>' '${out}/summary.json' '${PROJECT_SOURCE_DIR}/data/golden/${study}.json'")
    # The evaluator "compiled" (the performance study's compiled expression pendulum) caches
    # its shared objects under the build tree, never the real home.
    set_tests_properties(study.${study}.quick PROPERTIES LABELS study TIMEOUT 600
                         ENVIRONMENT "XDG_CACHE_HOME=${CMAKE_BINARY_DIR}/test-cache")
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
           COMMAND sh -c "rm -rf '${CMAKE_BINARY_DIR}/study-tests/run_all' && '$<TARGET_FILE:run_all>' --quick --out '${CMAKE_BINARY_DIR}/study-tests/run_all' && grep -q 'pendulum_sine/pendulum_sine.png' '${CMAKE_BINARY_DIR}/study-tests/run_all/REPORT.md' && grep -q 'difference (ours - paper)' '${CMAKE_BINARY_DIR}/study-tests/run_all/REPORT.md' && { test ! -x '$<TARGET_FILE_DIR:run_all>/nmpc_comparison' || grep -q 'CPU per step median (us)' '${CMAKE_BINARY_DIR}/study-tests/run_all/REPORT.md'; }")
  set_tests_properties(study.run_all.quick PROPERTIES LABELS study TIMEOUT 600)
  lookahead_add_study_test(stability_boundary)
  lookahead_add_study_test(robustness)
  # The sweep program on a paper case file: threads, MPI ranks, kill and resume, bad grids.
  if(TARGET sweep)
    set(sweep_program_script ${CMAKE_CURRENT_SOURCE_DIR}/studies/sweep_program_test.sh)
    foreach(mode threads kill_resume tampered bad_grid law)
      add_test(NAME study.sweep.${mode}
               COMMAND sh ${sweep_program_script} ${mode} $<TARGET_FILE:sweep>
                       ${PROJECT_SOURCE_DIR}/data/cases ${CMAKE_BINARY_DIR}/study-tests/sweep_${mode})
    endforeach()
    set_tests_properties(study.sweep.threads study.sweep.kill_resume study.sweep.tampered
                         study.sweep.bad_grid study.sweep.law
                         PROPERTIES LABELS "study;sweep" TIMEOUT 300)
    find_program(LOOKAHEAD_MPIEXEC NAMES mpirun mpiexec)
    if(TARGET lookahead_sweep_mpi AND LOOKAHEAD_MPIEXEC)
      add_test(NAME study.sweep.mpi
               COMMAND sh ${sweep_program_script} mpi $<TARGET_FILE:sweep>
                       ${PROJECT_SOURCE_DIR}/data/cases ${CMAKE_BINARY_DIR}/study-tests/sweep_mpi
                       ${LOOKAHEAD_MPIEXEC})
      set_tests_properties(study.sweep.mpi PROPERTIES LABELS "study;sweep" TIMEOUT 300)
    endif()
  endif()
  lookahead_add_study_test(variants)
  if(TARGET nmpc_comparison)
    lookahead_add_study_test(nmpc_comparison)
  endif()
  # The set-up time script (studies/FINDINGS.md) on bad arguments.
  add_test(NAME study.setup_time.usage
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/studies/setup_time_usage_test.sh
                   ${PROJECT_SOURCE_DIR}/studies/tools/setup_time.sh
                   ${CMAKE_BINARY_DIR}/study-tests/setup_time_usage)
  set_tests_properties(study.setup_time.usage PROPERTIES LABELS study TIMEOUT 60)
  # The study executables against bad inputs, interrupted and concurrent runs.
  add_test(NAME study.contract
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/studies/study_contract_test.sh
                   $<TARGET_FILE_DIR:pendulum_sine> ${CMAKE_BINARY_DIR}/study-tests/contract)
  set_tests_properties(study.contract PROPERTIES LABELS study TIMEOUT 600)
  if(TARGET performance)
    lookahead_add_study_test(performance)
  endif()
  # The generated C controllers (codegen) against track in sampled-data mode, compiled by the
  # system's C compiler (tests/codegen/codegen_equality_test.py).
  if(TARGET codegen AND Python3_Interpreter_FOUND)
    if(LOOKAHEAD_C_COMPILER)
      add_test(NAME codegen.equality
               COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/codegen/codegen_equality_test.py
                       $<TARGET_FILE_DIR:codegen> ${PROJECT_SOURCE_DIR}/data/cases
                       ${CMAKE_CURRENT_SOURCE_DIR}/codegen ${CMAKE_BINARY_DIR}/codegen-tests)
      set_tests_properties(codegen.equality PROPERTIES LABELS codegen TIMEOUT 600
                           ENVIRONMENT "CC=${LOOKAHEAD_C_COMPILER}")
    endif()
  endif()
  # The case-file programs: every paper case file against its study, the bad files
  # and flags, and a plant the toolkit does not ship (expression plants) against a compiled one.
  if(TARGET track)
    add_executable(compare_case_summaries cases/compare_case_summaries.cc)
    target_link_libraries(compare_case_summaries PRIVATE nlohmann_json::nlohmann_json)
    lookahead_set_warnings(compare_case_summaries)
    lookahead_test_optimization(compare_case_summaries)
    add_test(NAME cases.paper_case_files
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cases/paper_case_files_test.sh
                     $<TARGET_FILE_DIR:track> ${PROJECT_SOURCE_DIR}/data/cases
                     $<TARGET_FILE:compare_case_summaries> ${CMAKE_BINARY_DIR}/case-tests/paper)
    set_tests_properties(cases.paper_case_files PROPERTIES LABELS cases TIMEOUT 600)
    if(TARGET lookahead_expression)
      set(case_expressions ON)
    else()
      set(case_expressions OFF)
    endif()
    add_test(NAME cases.bad_files
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cases/bad_case_files_test.sh
                     $<TARGET_FILE_DIR:track> ${CMAKE_BINARY_DIR}/case-tests/bad ${case_expressions})
    set_tests_properties(cases.bad_files PROPERTIES LABELS cases TIMEOUT 600)
    add_test(NAME cases.tracking_boundary_program
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cases/tracking_boundary_program_test.sh
                     $<TARGET_FILE_DIR:track> ${CMAKE_BINARY_DIR}/case-tests/tracking_boundary)
    set_tests_properties(cases.tracking_boundary_program PROPERTIES LABELS cases TIMEOUT 300)
    # track on the NMPC case file, and the flags and programs an NMPC case refuses.
    if(TARGET lookahead_nmpc)
      add_test(NAME cases.nmpc_track
               COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cases/nmpc_case_test.sh
                       $<TARGET_FILE_DIR:track> ${PROJECT_SOURCE_DIR}/data/cases
                       ${CMAKE_BINARY_DIR}/case-tests/nmpc)
      set_tests_properties(cases.nmpc_track PROPERTIES LABELS "cases;nmpc" TIMEOUT 300)
    endif()
    # The controller variants of case files against the library.
    lookahead_add_test(cases/case_controller_variants_test LABELS cases STANDALONE
                       LINK lookahead_cases)
    set(case_variant_definitions "LOOKAHEAD_CASES_DIR=\"${PROJECT_SOURCE_DIR}/data/cases\"")
    if(TARGET lookahead_expression)
      list(APPEND case_variant_definitions LOOKAHEAD_TEST_WITH_EXPRESSIONS)
    endif()
    set_source_files_properties(cases/case_controller_variants_test.cc PROPERTIES
                                COMPILE_DEFINITIONS "${case_variant_definitions}")
    # Inputs that failed late (after computing) or said nothing: refused up front, or the run
    # written whole with the degenerate part said (expression case files, and sweep).
    if(TARGET lookahead_expression AND TARGET sweep)
      add_test(NAME cases.late_failures
               COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cases/late_failures_test.sh
                       $<TARGET_FILE_DIR:track> ${PROJECT_SOURCE_DIR}/data/cases
                       ${CMAKE_BINARY_DIR}/case-tests/late)
      set_tests_properties(cases.late_failures PROPERTIES LABELS cases TIMEOUT 600)
    endif()
    if(TARGET lookahead_expression)
      lookahead_add_test(cases/own_plant_case_test LABELS cases STANDALONE
                         LINK lookahead_cases)
      set_source_files_properties(cases/own_plant_case_test.cc PROPERTIES COMPILE_DEFINITIONS
        "LOOKAHEAD_PROGRAM_DIR=\"${CMAKE_BINARY_DIR}/studies\";LOOKAHEAD_CASES_DIR=\"${PROJECT_SOURCE_DIR}/data/cases\";LOOKAHEAD_SCRATCH_DIR=\"${CMAKE_BINARY_DIR}/case-tests/own\"")
    endif()
  endif()
endif()

# The Python module's pytest suite (tests/python, label python).
if(TARGET lookahead_python)
  add_subdirectory(python)
endif()
# The cross-front-end test (tests/crossfront, label crossfront): every settings schema entry
# through track's flag, the case file, a sweep point and run_case's keyword.
if(TARGET lookahead_python AND TARGET lookahead_expression AND TARGET track AND TARGET sweep)
  add_subdirectory(crossfront)
endif()

# The installed package, used by another project (tests/consumer): this build installed into a
# prefix under the build directory, then the consumer configured, built and run against it
# through find_package, and compiled by hand with pkg-config. Not in the sanitizer build: its
# library needs the sanitizer runtime, which a plain consumer does not link.
if(LOOKAHEAD_INSTALL AND NOT LOOKAHEAD_SANITIZE)
  set(consumer_work ${CMAKE_BINARY_DIR}/consumer-test)
  set(consumer_arguments
      -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${consumer_work}/prefix -DWORK_DIR=${consumer_work}
      -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
  set(consumer_script ${CMAKE_CURRENT_SOURCE_DIR}/cmake/consumer_test.cmake)
  add_test(NAME consumer.install
           COMMAND ${CMAKE_COMMAND} ${consumer_arguments} -DSTEP=install -P ${consumer_script})
  set_tests_properties(consumer.install PROPERTIES LABELS consumer FIXTURES_SETUP lookahead_prefix
                       TIMEOUT 300)
  add_test(NAME consumer.find_package
           COMMAND ${CMAKE_COMMAND} ${consumer_arguments} -DSTEP=find_package -P ${consumer_script})
  set_tests_properties(consumer.find_package PROPERTIES LABELS consumer
                       FIXTURES_REQUIRED lookahead_prefix TIMEOUT 600)
  find_program(LOOKAHEAD_PKG_CONFIG NAMES pkg-config pkgconf)
  if(LOOKAHEAD_PKG_CONFIG)
    add_test(NAME consumer.pkg_config
             COMMAND ${CMAKE_COMMAND} ${consumer_arguments} -DPKG_CONFIG=${LOOKAHEAD_PKG_CONFIG}
                     -DSTEP=pkg_config -P ${consumer_script})
    set_tests_properties(consumer.pkg_config PROPERTIES LABELS consumer
                         FIXTURES_REQUIRED lookahead_prefix TIMEOUT 600)
  endif()
  # The same for lookahead::expression (tests/consumer_expression: an expression plant).
  if(TARGET lookahead_expression)
    set(expression_consumer_arguments
        -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${consumer_work}/prefix
        -DWORK_DIR=${consumer_work}/expression
        -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer_expression
        -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
        "-DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
    add_test(NAME consumer.expression_find_package
             COMMAND ${CMAKE_COMMAND} ${expression_consumer_arguments} -DSTEP=find_package
                     -P ${consumer_script})
    set_tests_properties(consumer.expression_find_package PROPERTIES LABELS consumer
                         FIXTURES_REQUIRED lookahead_prefix TIMEOUT 600)
    if(LOOKAHEAD_PKG_CONFIG)
      add_test(NAME consumer.expression_pkg_config
               COMMAND ${CMAKE_COMMAND} ${expression_consumer_arguments}
                       -DPKG_CONFIG=${LOOKAHEAD_PKG_CONFIG} -DPKG_CONFIG_PACKAGE=lookahead-expression
                       -DSTEP=pkg_config -P ${consumer_script})
      set_tests_properties(consumer.expression_pkg_config PROPERTIES LABELS consumer
                           FIXTURES_REQUIRED lookahead_prefix TIMEOUT 600)
    endif()
  endif()
  # lookahead::cases and lookahead::sweep_cases (tests/consumer_cases: a case file read and
  # swept by a program of one's own).
  if(TARGET lookahead_sweep_cases)
    set(cases_consumer_arguments
        -DBUILD_DIR=${CMAKE_BINARY_DIR} -DPREFIX=${consumer_work}/prefix
        -DWORK_DIR=${consumer_work}/cases
        -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer_cases
        -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
        "-DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
    add_test(NAME consumer.cases_find_package
             COMMAND ${CMAKE_COMMAND} ${cases_consumer_arguments} -DSTEP=find_package
                     -P ${consumer_script})
    set_tests_properties(consumer.cases_find_package PROPERTIES LABELS consumer
                         FIXTURES_REQUIRED lookahead_prefix TIMEOUT 600)
  endif()
endif()
# The README's copies of the consumer's files equal the files, and so do the reference pages'
# copies (the consumer programs, the two-tank case file).
add_test(NAME consumer.readme_copy
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/readme_copy_test.cmake)
set_tests_properties(consumer.readme_copy PROPERTIES LABELS consumer)
# Every relative link of the Markdown pages names a file and heading that exist, and the README
# links to every reference page.
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.links
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/markdown_links.py
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.links PROPERTIES LABELS docs)
endif()
# Heavy checks (a fresh build of their own), registered with LOOKAHEAD_HEAVY_TESTS: the README's
# install command verbatim on a fresh build directory.
if(LOOKAHEAD_HEAVY_TESTS)
  add_test(NAME docs.install_command
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/docs/install_command_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR}/install-command-test)
  set_tests_properties(docs.install_command PROPERTIES LABELS "heavy;docs" TIMEOUT 1800)
endif()
foreach(page IN ITEMS lib data/cases)
  string(REPLACE "/" "_" page_name "${page}")
  add_test(NAME docs.copies.${page_name}
           COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/${page}/README.md
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/readme_copy_test.cmake)
  set_tests_properties(docs.copies.${page_name} PROPERTIES LABELS docs)
endforeach()
# The settings table of data/cases/README.md (between <!-- settings-table --> and
# <!-- /settings-table -->) equals the one generated from the settings schema; the failure says
# how to regenerate it (settings_table --write).
if(TARGET settings_table)
  add_test(NAME docs.settings_table
           COMMAND settings_table --check ${PROJECT_SOURCE_DIR}/data/cases/README.md)
  set_tests_properties(docs.settings_table PROPERTIES LABELS docs)
endif()
# The API reference (lib/cmake/docs.cmake): Doxygen over the public headers with the target
# docs' settings fails on any warning, an undocumented public declaration or a doc error.
if(TARGET docs)
  add_test(NAME docs.doxygen COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_BINARY_DIR}/docs/Doxyfile.check)
  set_tests_properties(docs.doxygen PROPERTIES LABELS docs TIMEOUT 120)
endif()
