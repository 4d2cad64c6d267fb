# The lookahead library: plants, integrators, prediction, control, analysis, io.
add_library(lookahead
  src/core/errors.cc
  src/core/interruption.cc
  src/core/validation.cc
  src/core/thread_cpu_time.cc
  src/systems/ode_system.cc
  src/systems/plant.cc
  src/systems/finite_difference_jacobian.cc
  src/systems/lti_plant.cc
  src/systems/inverted_pendulum_plant.cc
  src/systems/unicycle_point_ahead_plant.cc
  src/systems/quadrotor_plant.cc
  src/systems/memoryless_plant.cc
  src/systems/extended_precision_models.cc
  src/integrators/integrator.cc
  src/integrators/integrator_statistics.cc
  src/integrators/integrator_config.cc
  src/integrators/integrator_registry.cc
  src/integrators/fixed_step_grid.cc
  src/integrators/fixed_step_integrator.cc
  src/integrators/cvodes_integrator.cc
  src/integrators/sundials_compat.h
  src/integrators/odeint_runge_kutta4_integrator.cc
  src/integrators/odeint_adaptive_integrators.cc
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
  src/analysis/leading_order_fit.cc
  src/analysis/lookahead_comparison.cc
  src/analysis/comparison_point.cc
  src/analysis/closed_loop_rest.cc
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
  src/control/control_law.cc
  src/control/newton_step.cc
  src/control/input_norm_constraint.cc
  src/control/input_limits.cc
  src/control/halfspace_projection.cc
  src/control/integral_barrier_filter.cc
  src/control/newton_direction_solver.cc
  src/control/newton_flow_controller.cc
  src/control/memoryless_newton.cc
  src/simulation/closed_loop_system.cc
  src/simulation/simulation_config.cc
  src/simulation/simulation_result.cc
  src/simulation/measurement_noise.cc
  src/simulation/interval_integrators.cc
  src/simulation/closed_loop_simulator.cc
  src/simulation/sample_recorder.cc
  src/simulation/closed_loop_case.cc
  src/simulation/closed_loop_case_overrides.cc
  src/simulation/memoryless_experiment.cc
  src/simulation/metrics.cc
  src/simulation/platoon_config.cc
  src/simulation/platoon_geometry.cc
  src/simulation/platoon_simulator.cc
  src/simulation/platoon_metrics.cc
  src/io/atomic_file.cc
  src/io/staged_directory.cc
  src/io/output_listing.cc
  src/io/csv_table.cc
  src/io/json_summary.cc
  src/io/gnuplot_figure.cc
  src/io/file_name_slug.cc
  src/sweep/sweep_grid.cc
  src/sweep/sweep_row.cc
  src/sweep/sweep_table.cc
  src/sweep/sweep_checkpoint.cc
  src/sweep/sweep_work_queue.cc
  src/sweep/sweep_progress.cc
  src/sweep/sweep_collector.cc
  src/sweep/sweep_runner.cc
  src/sweep/mpi_launch.cc
  src/nmpc/nmpc_options.cc
  src/simulation/step_compute_statistics.cc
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
# Records the files of a unity-built target for the test tests.unity_name_clashes (a line
# "<target> <file>;<file>..." in the global property LOOKAHEAD_UNITY_GROUPS; files compiled on
# their own are left out).
function(lookahead_record_unity_sources target)
  get_target_property(sources ${target} SOURCES)
  get_target_property(source_dir ${target} SOURCE_DIR)
  set(files "")
  foreach(source IN LISTS sources)
    get_source_file_property(alone ${source} TARGET_DIRECTORY ${target} SKIP_UNITY_BUILD_INCLUSION)
    if(source MATCHES "\\.cc$" AND NOT alone)
      get_filename_component(path ${source} ABSOLUTE BASE_DIR ${source_dir})
      list(APPEND files ${path})
    endif()
  endforeach()
  set_property(GLOBAL APPEND_STRING PROPERTY LOOKAHEAD_UNITY_GROUPS "${target} ${files}\n")
endfunction()

# Unity build: the files are compiled in batches of 8, so Eigen's headers are parsed and their
# common instantiations generated once per batch instead of once per file (measured: a batch of
# 8 small files takes about half their separate CPU time). Names in a file's anonymous namespace
# must therefore be unique across the library (e.g. kBoundarySearchContext, not kContext), or a
# helper of one file could be picked by overload resolution in another. Compiled on their own:
# the CVODES and odeint integrators, whose private workspaces hold anonymous-namespace types
# (GCC's -Wsubobject-linkage outside the main file), and the two files that instantiate
# Boost.Multiprecision (reference-mp and the plants' extended-precision models), so that no
# batch parses it.
set_target_properties(lookahead PROPERTIES UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD}
                                           UNITY_BUILD_BATCH_SIZE 8)
set_source_files_properties(
  src/integrators/cvodes_integrator.cc src/integrators/odeint_runge_kutta4_integrator.cc
  src/integrators/odeint_adaptive_integrators.cc
  src/integrators/reference_mp_integrator.cc src/systems/extended_precision_models.cc
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
lookahead_record_unity_sources(lookahead)

# Expression plants and references (lookahead::expression): f, h and r(t) as text, parsed and
# differentiated by GiNaC, evaluated by muParser. A target of its own because GiNaC is
# GPL-2.0-or-later: a program that links only lookahead::lookahead is not bound by it. Built
# when both are found (pkg-config files ginac and muparser), unless LOOKAHEAD_BUILD_EXPRESSIONS
# is OFF.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LOOKAHEAD_GINAC QUIET IMPORTED_TARGET ginac)
  pkg_check_modules(LOOKAHEAD_MUPARSER QUIET IMPORTED_TARGET muparser)
endif()
if(LOOKAHEAD_GINAC_FOUND AND LOOKAHEAD_MUPARSER_FOUND)
  set(lookahead_expression_dependencies_found ON)
else()
  set(lookahead_expression_dependencies_found OFF)
endif()
option(LOOKAHEAD_BUILD_EXPRESSIONS "Build lookahead::expression (needs GiNaC and muParser)"
       ${lookahead_expression_dependencies_found})
if(LOOKAHEAD_BUILD_EXPRESSIONS)
  if(NOT lookahead_expression_dependencies_found)
    message(FATAL_ERROR "LOOKAHEAD_BUILD_EXPRESSIONS is ON but GiNaC (pkg-config ginac) or "
                        "muParser (pkg-config muparser) was not found: install libginac-dev "
                        "and libmuparser-dev, or set it OFF")
  endif()
  # GiNaC is included only by symbolic_expression.cc, muParser only by bytecode_program.cc,
  # Boost.Multiprecision only by extended_precision_tape.cc.
  add_library(lookahead_expression
    src/expression/expression_error.cc
    src/expression/expression_names.cc
    src/expression/symbolic_expression.cc
    src/expression/bytecode_program.cc
    src/expression/tape.cc
    src/expression/extended_precision_tape.cc
    src/expression/model_evaluator.cc
    src/expression/expression_plant.cc
    src/expression/expression_reference.cc
  )
  add_library(lookahead::expression ALIAS lookahead_expression)
  set_target_properties(lookahead_expression PROPERTIES EXPORT_NAME expression)
  target_link_libraries(lookahead_expression
    PUBLIC lookahead
    PRIVATE PkgConfig::LOOKAHEAD_GINAC PkgConfig::LOOKAHEAD_MUPARSER)
  lookahead_set_warnings(lookahead_expression)
  # A unity build like the core, except the file that includes GiNaC and the one that
  # instantiates the tape in Boost.Multiprecision (no other batch parses either).
  set_target_properties(lookahead_expression PROPERTIES UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD}
                                                        UNITY_BUILD_BATCH_SIZE 8)
  set_source_files_properties(src/expression/symbolic_expression.cc
                              src/expression/extended_precision_tape.cc
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  lookahead_record_unity_sources(lookahead_expression)
endif()

# Case files (lookahead::cases): a tracking case, its integrators and its analysis settings from
# one TOML file (cases/case_file.h). toml++ (Debian libtomlplusplus-dev: a compiled shared
# library, libtomlplusplus.so.3, with a CMake package) is included only by
# src/cases/toml_document.cc. With lookahead::expression built, case files take expression
# plants and references too (a program linking both is then bound by GiNaC's GPL). A unity
# build like the core, except the one file that includes toml++.
find_package(tomlplusplus 3 CONFIG QUIET)
option(LOOKAHEAD_BUILD_CASES "Build lookahead::cases (needs toml++)" ${tomlplusplus_FOUND})
if(LOOKAHEAD_BUILD_CASES)
  if(NOT tomlplusplus_FOUND)
    message(FATAL_ERROR "LOOKAHEAD_BUILD_CASES is ON but toml++ was not found: install "
                        "libtomlplusplus-dev, or set it OFF")
  endif()
  add_library(lookahead_cases
    src/cases/case_file_error.cc
    src/cases/case_file_text.cc
    src/cases/toml_document.cc
    src/cases/section_reader.cc
    src/cases/plant_section.cc
    src/cases/reference_section.cc
    src/cases/controller_variants_section.cc
    src/cases/case_file.cc
    src/cases/nmpc_section.cc
  )
  add_library(lookahead::cases ALIAS lookahead_cases)
  set_target_properties(lookahead_cases PROPERTIES EXPORT_NAME cases)
  target_link_libraries(lookahead_cases PUBLIC lookahead PRIVATE tomlplusplus::tomlplusplus)
  if(TARGET lookahead_expression)
    target_link_libraries(lookahead_cases PRIVATE lookahead_expression)
    target_compile_definitions(lookahead_cases PRIVATE LOOKAHEAD_CASES_WITH_EXPRESSIONS)
  endif()
  lookahead_set_warnings(lookahead_cases)
  set_target_properties(lookahead_cases PROPERTIES UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD}
                                                   UNITY_BUILD_BATCH_SIZE 8)
  set_source_files_properties(src/cases/toml_document.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  lookahead_record_unity_sources(lookahead_cases)
endif()

# Sweeps over MPI ranks (lookahead::sweep_mpi, sweep/mpi_sweep_runner.h): the MPI C API (found
# through the CXX component: the project enables no C compiler)
# (Debian libopenmpi-dev), in a target of its own so that the core never needs MPI. Built when
# MPI is found, unless LOOKAHEAD_BUILD_MPI is set OFF.
find_package(MPI COMPONENTS CXX QUIET)
option(LOOKAHEAD_BUILD_MPI "Build lookahead::sweep_mpi (needs an MPI library)" ${MPI_CXX_FOUND})
if(LOOKAHEAD_BUILD_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "LOOKAHEAD_BUILD_MPI is ON but no MPI was found: install "
                        "libopenmpi-dev, or set it OFF")
  endif()
  add_library(lookahead_sweep_mpi src/sweep_mpi/mpi_sweep_runner.cc)
  add_library(lookahead::sweep_mpi ALIAS lookahead_sweep_mpi)
  set_target_properties(lookahead_sweep_mpi PROPERTIES EXPORT_NAME sweep_mpi)
  target_link_libraries(lookahead_sweep_mpi PUBLIC lookahead PRIVATE MPI::MPI_CXX)
  # The C API only: no C++ bindings pulled in by mpi.h.
  target_compile_definitions(lookahead_sweep_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  lookahead_set_warnings(lookahead_sweep_mpi)
endif()

# A case file over a sweep grid (lookahead::sweep_cases, sweep/case_sweep.h): the points'
# values written into the file's TOML table (toml++ in this one file) before the case loader
# reads it.
if(TARGET lookahead_cases)
  add_library(lookahead_sweep_cases src/sweep_cases/case_sweep.cc)
  add_library(lookahead::sweep_cases ALIAS lookahead_sweep_cases)
  set_target_properties(lookahead_sweep_cases PROPERTIES EXPORT_NAME sweep_cases)
  target_link_libraries(lookahead_sweep_cases PUBLIC lookahead_cases lookahead
                        PRIVATE tomlplusplus::tomlplusplus)
  lookahead_set_warnings(lookahead_sweep_cases)
endif()

# The tracking NMPC baseline (lookahead::nmpc, nmpc/nmpc_controller.h): multiple shooting over
# the lookahead integrator, solved by IPOPT (Debian coinor-libipopt-dev, pkg-config ipopt),
# included only by src/nmpc/nmpc_controller.cc. A target of its own so that the core never
# needs IPOPT; NmpcOptions and its validation are in the core, so that case files read an
# [nmpc] section without it. Built when IPOPT is found, unless LOOKAHEAD_BUILD_NMPC is set OFF.
if(PkgConfig_FOUND)
  pkg_check_modules(LOOKAHEAD_IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
option(LOOKAHEAD_BUILD_NMPC "Build lookahead::nmpc (needs IPOPT)" ${LOOKAHEAD_IPOPT_FOUND})
if(LOOKAHEAD_BUILD_NMPC)
  if(NOT LOOKAHEAD_IPOPT_FOUND)
    message(FATAL_ERROR "LOOKAHEAD_BUILD_NMPC is ON but IPOPT (pkg-config ipopt) was not "
                        "found: install coinor-libipopt-dev, or set it OFF")
  endif()
  add_library(lookahead_nmpc
    src/nmpc/multiple_shooting_problem.cc
    src/nmpc/nmpc_controller.cc
    src/nmpc/nmpc_compute_statistics.cc
    src/nmpc/nmpc_closed_loop.cc
    src/nmpc/nmpc_case.cc
  )
  add_library(lookahead::nmpc ALIAS lookahead_nmpc)
  set_target_properties(lookahead_nmpc PROPERTIES EXPORT_NAME nmpc)
  target_link_libraries(lookahead_nmpc PUBLIC lookahead PRIVATE PkgConfig::LOOKAHEAD_IPOPT)
  lookahead_set_warnings(lookahead_nmpc)
endif()

if(LOOKAHEAD_INSTALL)
  include(cmake/install.cmake)
endif()
include(cmake/docs.cmake)
