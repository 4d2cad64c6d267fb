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
lookahead_add_test(integrators/integrator_config_test LABELS unit)
lookahead_add_test(integrators/integrator_contract_test LABELS unit)
lookahead_add_test(integrators/integrator_lti_accuracy_test LABELS unit sensitivity)
lookahead_add_test(integrators/convergence_order_test LABELS unit sensitivity)
lookahead_add_test(integrators/sensitivity_finite_difference_test LABELS unit sensitivity)
lookahead_add_test(integrators/cvodes_integrator_test LABELS unit sensitivity)
lookahead_add_test(integrators/odeint_integrator_test LABELS unit sensitivity)
lookahead_add_test(analysis/lti_closed_form_test LABELS unit)
lookahead_add_test(analysis/position_example_test LABELS unit)
