# The lookahead library: plants, integrators, prediction, control, analysis, io.
add_library(lookahead
  src/core/errors.cc
  src/core/validation.cc
  src/systems/ode_system.cc
  src/systems/plant.cc
  src/systems/finite_difference_jacobian.cc
  src/systems/lti_plant.cc
  src/systems/inverted_pendulum_plant.cc
  src/systems/unicycle_point_ahead_plant.cc
  src/systems/memoryless_plant.cc
  src/systems/extended_precision_models.cc
  src/integrators/integrator.cc
  src/integrators/integrator_statistics.cc
  src/integrators/integrator_config.cc
  src/integrators/fixed_step_grid.cc
  src/integrators/fixed_step_integrator.cc
  src/integrators/cvodes_integrator.cc
  src/integrators/sundials_compat.h
  src/integrators/odeint_runge_kutta4_integrator.cc
  src/integrators/odeint_dopri5_integrator.cc
  src/integrators/odeint_fehlberg78_integrator.cc
  src/integrators/odeint_bulirsch_stoer_integrator.cc
  src/integrators/reference_mp_integrator.cc
  src/analysis/lti_closed_form.cc
  src/analysis/position_example.cc
  src/analysis/platoon_steady_state.cc
  src/analysis/equilibrium.cc
  src/analysis/closed_loop_jacobian.cc
  src/analysis/discrete_step_jacobian.cc
  src/analysis/spectral.cc
  src/analysis/closed_loop_stability.cc
  src/analysis/parameter_grid.cc
  src/analysis/boundary_search.cc
  src/analysis/case_boundary.cc
  src/analysis/stability_map.cc
  src/analysis/envelope_growth_rate.cc
  src/analysis/line_fit.cc
  src/analysis/lookahead_comparison.cc
  src/analysis/reference_mp_prediction.cc
  src/analysis/tolerance_proportionality.cc
  src/prediction/derivative_method.cc
  src/prediction/predictor.cc
  src/control/reference.cc
  src/control/constant_reference.cc
  src/control/ramp_reference.cc
  src/control/sinusoid_reference.cc
  src/control/sum_reference.cc
  src/control/gain_schedule.cc
  src/control/newton_direction_solver.cc
  src/control/newton_flow_controller.cc
  src/control/memoryless_newton.cc
  src/simulation/closed_loop_system.cc
  src/simulation/simulation_config.cc
  src/simulation/closed_loop_simulator.cc
  src/simulation/closed_loop_case.cc
  src/simulation/memoryless_experiment.cc
  src/simulation/metrics.cc
  src/simulation/platoon_config.cc
  src/simulation/platoon_geometry.cc
  src/simulation/platoon_simulator.cc
  src/simulation/platoon_metrics.cc
  src/io/atomic_file.cc
  src/io/staged_directory.cc
  src/io/csv_table.cc
  src/io/json_summary.cc
  src/io/gnuplot_figure.cc
)
add_library(lookahead::lookahead ALIAS lookahead)
include(GNUInstallDirs)
# lookahead/version.h: LOOKAHEAD_VERSION, the project version, for the library and its users.
configure_file(include/lookahead/version.h.in include/lookahead/version.h @ONLY)
target_include_directories(lookahead PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Consumers inherit the standard the headers need.
target_compile_features(lookahead PUBLIC cxx_std_20)
set_target_properties(lookahead PROPERTIES EXPORT_NAME lookahead)
target_link_libraries(lookahead
  PUBLIC Eigen3::Eigen Boost::headers Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunnonlinsolnewton_shared
          SUNDIALS::sunnonlinsolfixedpoint_shared)
lookahead_set_warnings(lookahead)
# Unity build: the files are compiled in batches of 8, so Eigen's headers are parsed and their
# common instantiations generated once per batch instead of once per file (measured: a batch of
# 8 small files takes about half their separate CPU time). Compiled on their own: files whose
# anonymous-namespace names would collide with another file's (a file-scope kContext;
# kNaN and DivergenceReason in both simulators) and the CVODES and odeint integrators, whose
# private workspaces hold anonymous-namespace types (GCC's -Wsubobject-linkage outside the
# main file). The two files that instantiate Boost.Multiprecision (reference-mp and the plants'
# extended-precision models) are compiled on their own too, so that no batch parses it.
# A new file with such names goes in this list too.
set_target_properties(lookahead PROPERTIES UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD}
                                           UNITY_BUILD_BATCH_SIZE 8)
set_source_files_properties(
  src/analysis/boundary_search.cc src/analysis/equilibrium.cc src/io/csv_table.cc
  src/integrators/integrator_config.cc src/prediction/predictor.cc
  src/simulation/platoon_simulator.cc src/analysis/case_boundary.cc
  src/analysis/envelope_growth_rate.cc src/analysis/closed_loop_stability.cc
  src/analysis/lookahead_comparison.cc src/simulation/simulation_config.cc
  src/simulation/memoryless_experiment.cc
  src/integrators/cvodes_integrator.cc src/integrators/odeint_dopri5_integrator.cc
  src/integrators/odeint_runge_kutta4_integrator.cc
  src/integrators/odeint_fehlberg78_integrator.cc src/integrators/odeint_bulirsch_stoer_integrator.cc
  src/integrators/reference_mp_integrator.cc src/systems/extended_precision_models.cc
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

if(LOOKAHEAD_INSTALL)
  include(cmake/install.cmake)
endif()
