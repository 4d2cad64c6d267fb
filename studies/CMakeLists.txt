# Study executables: thin programs that parse flags, build objects by name, run, write results.
# By kind, one folder each: paper/ (the studies run_all runs, and run_all), programs/ (the
# case-file programs), tools/ (timings and checks of the toolkit itself); common/ is what the
# paper's studies and the programs share, <kind>/common/ what only that kind uses. Every
# executable is built into build/studies/ whatever its folder.
find_package(CLI11 CONFIG REQUIRED)

# Shared command line, exit-status mapping and progress display of the study executables, and
# run_all's child jobs and report (paper/common/).
add_library(lookahead_study_common
  common/study_options.cc
  common/progress_reporter.cc
  paper/common/child_jobs.cc
  common/closed_loop_case.cc
  common/closed_loop_study.cc
  programs/common/figure_outputs.cc
  paper/common/paper_report.cc
)
target_include_directories(lookahead_study_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lookahead_study_common PUBLIC lookahead::lookahead CLI11::CLI11)
lookahead_set_warnings(lookahead_study_common)
# Unity build in two batches, one per core: every study waits for this library.
set_target_properties(lookahead_study_common PROPERTIES UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD}
                                                        UNITY_BUILD_BATCH_SIZE 4)
lookahead_record_unity_sources(lookahead_study_common)
# The studies are drivers (flags, files, figures); the numerical work is in the library, which
# keeps -O3, so they compile at -O1: their run time does not change (run_all 39 s either way)
# nor do their results (the golden tests compare them), and they compile in 13 % less CPU than
# at -O2 (108 s against 125 s of user CPU, 73 s against 85 s on 2 cores). The performance study
# times hand-written loops against the library and is compiled like the library instead.
function(lookahead_study_optimization target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
endfunction()
lookahead_study_optimization(lookahead_study_common)

# The pendulum-sine case timed by the performance study and its test (not built for run_all).
add_library(lookahead_benchmark_case tools/common/pendulum_sine_benchmark_case.cc)
target_link_libraries(lookahead_benchmark_case PUBLIC lookahead_study_common)
lookahead_set_warnings(lookahead_benchmark_case)

# `studies`: what run_all runs (the main command builds only this, the library and run_all).
add_custom_target(studies)

# lookahead_add_study(<kind> <name> [NOT_RUN_BY_RUN_ALL]): studies/<kind>/<name>.cc ->
# executable build/studies/<name>
function(lookahead_add_study kind name)
  cmake_parse_arguments(ARG "NOT_RUN_BY_RUN_ALL" "" "" ${ARGN})
  add_executable(${name} ${kind}/${name}.cc)
  target_link_libraries(${name} PRIVATE lookahead_study_common lookahead::lookahead CLI11::CLI11)
  lookahead_set_warnings(${name})
  lookahead_study_optimization(${name})
  if(NOT ARG_NOT_RUN_BY_RUN_ALL)
    add_dependencies(studies ${name})
  endif()
endfunction()

lookahead_add_study(tools convergence_table NOT_RUN_BY_RUN_ALL)
# The settings schema's key table for the reference docs (the docs.settings_table test).
lookahead_add_study(tools settings_table NOT_RUN_BY_RUN_ALL)
lookahead_add_study(paper platoon)
lookahead_add_study(paper memoryless)
lookahead_add_study(paper integrator_comparison)
lookahead_add_study(paper position_ramp)
lookahead_add_study(paper position_sine)
lookahead_add_study(paper pendulum_constant)
lookahead_add_study(paper pendulum_sine)
# The driver: runs every study next to it and writes REPORT.md from data/paper_values.csv.
lookahead_add_study(paper run_all)
target_compile_definitions(run_all PRIVATE LOOKAHEAD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
lookahead_add_study(paper stability_boundary)
# Robustness under model mismatch, noise and delay, on the sweep engine.
lookahead_add_study(paper robustness)
lookahead_add_study(paper variants)
# NR against the NMPC baseline (lookahead::nmpc), when IPOPT is found.
if(TARGET lookahead_nmpc)
  lookahead_add_study(paper nmpc_comparison)
  target_link_libraries(nmpc_comparison PRIVATE lookahead::nmpc)
  target_compile_definitions(run_all PRIVATE LOOKAHEAD_RUN_ALL_WITH_NMPC)
endif()

# The performance study times the toolkit with Google Benchmark and calls CVODES
# directly for its raw baseline.
find_package(benchmark CONFIG)
if(benchmark_FOUND)
  # Run by run_all only with --with-performance: not part of `studies`.
  lookahead_add_study(tools performance NOT_RUN_BY_RUN_ALL)
  target_compile_options(performance PRIVATE $<$<CONFIG:Release>:-O3>)  # like the library
  target_link_libraries(performance PRIVATE lookahead_benchmark_case benchmark::benchmark
                        SUNDIALS::cvodes_shared
                        SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
                        SUNDIALS::sunlinsoldense_shared)
  # The expression pendulum's rows (ratio_expression_to_compiled), when that target is built.
  if(TARGET lookahead_expression)
    target_link_libraries(performance PRIVATE lookahead::expression lookahead::codegen)
    target_compile_definitions(performance PRIVATE LOOKAHEAD_HAVE_EXPRESSIONS=1)
  endif()
endif()

# The case-file programs: track, boundary and compare, each on one case file. In the
# target `programs`, not in `studies` (run_all does not run them; the README's main command does
# not build them); the test command builds everything. Built when lookahead::cases is.
if(TARGET lookahead_cases)
  add_library(lookahead_case_program programs/common/case_program.cc)
  target_link_libraries(lookahead_case_program PUBLIC lookahead_study_common lookahead::cases)
  lookahead_set_warnings(lookahead_case_program)
  lookahead_study_optimization(lookahead_case_program)
  add_custom_target(programs)
  foreach(program track boundary compare)
    lookahead_add_study(programs ${program} NOT_RUN_BY_RUN_ALL)
    target_link_libraries(${program} PRIVATE lookahead_case_program)
    add_dependencies(programs ${program})
  endforeach()
  # track runs a case of controller.kind = "nmpc" when the NMPC baseline is built.
  if(TARGET lookahead_nmpc)
    target_link_libraries(track PRIVATE lookahead::nmpc)
    target_compile_definitions(track PRIVATE LOOKAHEAD_TRACK_WITH_NMPC)
  endif()
  # codegen: the case's controller as C source (with the expression plants, lookahead::codegen).
  if(TARGET lookahead_codegen)
    lookahead_add_study(programs codegen NOT_RUN_BY_RUN_ALL)
    target_link_libraries(codegen PRIVATE lookahead_case_program lookahead::codegen)
    add_dependencies(programs codegen)
  endif()
endif()

# sweep: a case file over a grid, on threads or MPI ranks; one of the `programs`.
if(TARGET lookahead_sweep_cases)
  lookahead_add_study(programs sweep NOT_RUN_BY_RUN_ALL)
  add_dependencies(programs sweep)
  target_link_libraries(sweep PRIVATE lookahead_sweep_cases)
  if(TARGET lookahead_sweep_mpi)
    target_link_libraries(sweep PRIVATE lookahead_sweep_mpi)
    target_compile_definitions(sweep PRIVATE LOOKAHEAD_SWEEP_WITH_MPI)
  endif()
endif()
