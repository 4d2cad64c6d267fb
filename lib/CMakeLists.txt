# The lookahead library in layers (lib/cmake/layers.txt, bottom first): lookahead::core (core,
# kernels, systems, integrators, prediction, control, simulation, analysis: no file I/O, no
# JSON), lookahead::reporting above it (io, the summary.json and CSV writers of results in
# reporting/, the sweep engine and its tables), and the optional components below, each on the
# layers it needs. lookahead::lookahead is both required layers, for consumers.
include(cmake/layers.cmake)
lookahead_layer_sources(core lookahead_core_sources)
add_library(lookahead_core ${lookahead_core_sources})
lookahead_layer_sources(reporting lookahead_reporting_sources)
add_library(lookahead_reporting ${lookahead_reporting_sources})
add_library(lookahead INTERFACE)
target_link_libraries(lookahead INTERFACE lookahead_reporting lookahead_core)
add_library(lookahead::lookahead ALIAS lookahead)
add_library(lookahead::core ALIAS lookahead_core)
add_library(lookahead::reporting ALIAS lookahead_reporting)
# The layers hold at build time: an upward include anywhere in lib/ (a file including a layer
# above its own, or the core including nlohmann-json) fails the build of lookahead_core, by the
# script the test tests.layers runs (tests/cmake/check_layers.py; rerun when a file changes).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(PROJECT_IS_TOP_LEVEL AND Python3_Interpreter_FOUND)
  file(GLOB_RECURSE lookahead_layer_files CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/include/lookahead/*.h ${CMAKE_CURRENT_SOURCE_DIR}/src/*.h
       ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers_checked.stamp
    COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/cmake/check_layers.py
            ${CMAKE_CURRENT_SOURCE_DIR}
    COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/layers_checked.stamp
    DEPENDS ${lookahead_layer_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/layers.txt
            ${PROJECT_SOURCE_DIR}/tests/cmake/check_layers.py
    COMMENT "Checking the include graph of lib/ against lib/cmake/layers.txt" VERBATIM)
  add_custom_target(lookahead_layer_check
                    DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers_checked.stamp)
  add_dependencies(lookahead_core lookahead_layer_check)
endif()
include(GNUInstallDirs)
# lookahead/version.h: LOOKAHEAD_VERSION, the project version, for the library and its users.
configure_file(include/lookahead/version.h.in include/lookahead/version.h @ONLY)
target_include_directories(lookahead_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Consumers inherit the standard the headers need.
target_compile_features(lookahead_core PUBLIC cxx_std_20)
set_target_properties(lookahead PROPERTIES EXPORT_NAME lookahead)
set_target_properties(lookahead_core PROPERTIES EXPORT_NAME core)
set_target_properties(lookahead_reporting PROPERTIES EXPORT_NAME reporting)
target_link_libraries(lookahead_core
  PUBLIC Eigen3::Eigen Boost::headers Threads::Threads
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunnonlinsolnewton_shared
          SUNDIALS::sunnonlinsolfixedpoint_shared)
# The reporting layer writes JSON: nlohmann-json is its dependency, never the core's.
target_link_libraries(lookahead_reporting PUBLIC lookahead_core nlohmann_json::nlohmann_json)
lookahead_set_warnings(lookahead_core)
lookahead_set_warnings(lookahead_reporting)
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
set_target_properties(lookahead_core lookahead_reporting PROPERTIES
                      UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
set_source_files_properties(
  src/integrators/cvodes_integrator.cc src/integrators/odeint_runge_kutta4_integrator.cc
  src/integrators/odeint_adaptive_integrators.cc
  src/integrators/reference_mp_integrator.cc src/systems/extended_precision_models.cc
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
lookahead_record_unity_sources(lookahead_core)
lookahead_record_unity_sources(lookahead_reporting)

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
  lookahead_layer_sources(expression lookahead_expression_sources)
  add_library(lookahead_expression ${lookahead_expression_sources})
  add_library(lookahead::expression ALIAS lookahead_expression)
  set_target_properties(lookahead_expression PROPERTIES EXPORT_NAME expression)
  target_link_libraries(lookahead_expression
    PUBLIC lookahead_core
    PRIVATE PkgConfig::LOOKAHEAD_GINAC PkgConfig::LOOKAHEAD_MUPARSER)
  lookahead_set_warnings(lookahead_expression)
  # The evaluator "compiled": the system's C compiler found now (LOOKAHEAD_CC overrides it at
  # run time) and dlopen.
  find_program(LOOKAHEAD_C_COMPILER NAMES cc gcc clang
               DOC "C compiler for expression plants with the evaluator compiled")
  if(NOT LOOKAHEAD_C_COMPILER)
    set(LOOKAHEAD_C_COMPILER "")
  endif()
  set_source_files_properties(src/expression/compiled_plant.cc PROPERTIES
    COMPILE_DEFINITIONS "LOOKAHEAD_DEFAULT_C_COMPILER=\"${LOOKAHEAD_C_COMPILER}\""
    SKIP_UNITY_BUILD_INCLUSION ON)
  target_link_libraries(lookahead_expression PRIVATE ${CMAKE_DL_LIBS})
  # A unity build like the core, except the file that includes GiNaC and the one that
  # instantiates the tape in Boost.Multiprecision (no other batch parses either).
  set_target_properties(lookahead_expression PROPERTIES UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD}
                                                        UNITY_BUILD_BATCH_SIZE 8)
  set_source_files_properties(src/expression/symbolic_expression.cc
                              src/expression/extended_precision_tape.cc
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  lookahead_record_unity_sources(lookahead_expression)

  # Expression plants as C99 source (lookahead::codegen, codegen/plant_c_source.h): built with
  # lookahead::expression, whose tape it prints.
  # The generated controllers (codegen/controller_c_source.h) live here too: the controller
  # around the plant's C, the reference's C (an expression reference's tape printed as the
  # plant's), the demo and its CMakeLists.txt.
  lookahead_layer_sources(codegen lookahead_codegen_sources)
  add_library(lookahead_codegen ${lookahead_codegen_sources})
  add_library(lookahead::codegen ALIAS lookahead_codegen)
  set_target_properties(lookahead_codegen PROPERTIES EXPORT_NAME codegen)
  target_link_libraries(lookahead_codegen PUBLIC lookahead_expression lookahead_reporting lookahead_core
                        PRIVATE ${CMAKE_DL_LIBS})
  # codegen/loaded_controller.h: a generated controller compiled and loaded with dlopen.
  target_compile_definitions(lookahead_codegen PRIVATE LOOKAHEAD_CODEGEN_WITH_EXPRESSIONS)
  lookahead_set_warnings(lookahead_codegen)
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
  lookahead_layer_sources(cases lookahead_cases_sources)
  add_library(lookahead_cases ${lookahead_cases_sources})
  add_library(lookahead::cases ALIAS lookahead_cases)
  set_target_properties(lookahead_cases PROPERTIES EXPORT_NAME cases)
  target_link_libraries(lookahead_cases PUBLIC lookahead_reporting PRIVATE tomlplusplus::tomlplusplus)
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
  lookahead_layer_sources(sweep_mpi lookahead_sweep_mpi_sources)
  add_library(lookahead_sweep_mpi ${lookahead_sweep_mpi_sources})
  add_library(lookahead::sweep_mpi ALIAS lookahead_sweep_mpi)
  set_target_properties(lookahead_sweep_mpi PROPERTIES EXPORT_NAME sweep_mpi)
  target_link_libraries(lookahead_sweep_mpi PUBLIC lookahead_reporting PRIVATE MPI::MPI_CXX)
  # The C API only: no C++ bindings pulled in by mpi.h.
  target_compile_definitions(lookahead_sweep_mpi PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  lookahead_set_warnings(lookahead_sweep_mpi)
endif()

# A case file over a sweep grid (lookahead::sweep_cases, sweep/case_sweep.h): the points'
# values written into the file's TOML table (toml++ in this one file) before the case loader
# reads it.
if(TARGET lookahead_cases)
  lookahead_layer_sources(sweep_cases lookahead_sweep_cases_sources)
  add_library(lookahead_sweep_cases ${lookahead_sweep_cases_sources})
  add_library(lookahead::sweep_cases ALIAS lookahead_sweep_cases)
  set_target_properties(lookahead_sweep_cases PROPERTIES EXPORT_NAME sweep_cases)
  target_link_libraries(lookahead_sweep_cases PUBLIC lookahead_cases lookahead_reporting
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
  lookahead_layer_sources(nmpc lookahead_nmpc_sources)
  add_library(lookahead_nmpc ${lookahead_nmpc_sources})
  add_library(lookahead::nmpc ALIAS lookahead_nmpc)
  set_target_properties(lookahead_nmpc PROPERTIES EXPORT_NAME nmpc)
  target_link_libraries(lookahead_nmpc PUBLIC lookahead_reporting PRIVATE PkgConfig::LOOKAHEAD_IPOPT)
  lookahead_set_warnings(lookahead_nmpc)
endif()

if(LOOKAHEAD_INSTALL)
  include(cmake/install.cmake)
endif()
include(cmake/docs.cmake)
