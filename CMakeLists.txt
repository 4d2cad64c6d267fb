# Lookahead toolkit: tracking control by lookahead simulation (Wardi, Seatzu, Egerstedt, Buckley).
cmake_minimum_required(VERSION 3.21)
project(lookahead VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Built with add_subdirectory by another project, the toolkit is just the library: tests,
# studies and -Werror default to ON only when it is the top-level project.
option(LOOKAHEAD_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(LOOKAHEAD_BUILD_STUDIES "Build the study executables" ${PROJECT_IS_TOP_LEVEL})
option(LOOKAHEAD_WARNINGS_AS_ERRORS "Treat warnings as errors on the project's own targets"
       ${PROJECT_IS_TOP_LEVEL})
option(LOOKAHEAD_INSTALL "Generate the install rules (library, headers, CMake package, .pc)" ON)
# A precompiled GoogleTest and Eigen header for the tests (measured: 38 % less CPU for them).
# Not for the studies: there GCC's header of CLI11, nlohmann-json and Eigen is 196 MB and
# loading it costs as much CPU as parsing them. With ccache, set
# CCACHE_SLOPPINESS=pch_defines,time_macros to keep cache hits.
option(LOOKAHEAD_PRECOMPILED_HEADERS "Precompile GoogleTest and Eigen for the tests" ON)
option(LOOKAHEAD_UNITY_BUILD "Compile the libraries' and tests' files in batches (faster full builds)" ON)
option(LOOKAHEAD_HEAVY_TESTS "Register the heavy tests (label heavy: fresh builds of their own), which CI runs apart" OFF)
option(LOOKAHEAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(SUNDIALS 6 REQUIRED CONFIG)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
# The Python module lookahead (lib/python, pybind11): ON when pybind11 and a Python 3 with NumPy
# and its headers are found (Debian pybind11-dev, python3-dev, python3-numpy), for the top-level
# project without sanitizers (an instrumented module would need the sanitizer runtime preloaded).
include(lib/python/find_python.cmake)
set(lookahead_python_default OFF)
if(LOOKAHEAD_PYTHON_AVAILABLE AND PROJECT_IS_TOP_LEVEL AND NOT LOOKAHEAD_SANITIZE)
  set(lookahead_python_default ON)
endif()
option(LOOKAHEAD_BUILD_PYTHON "Build the Python module lookahead (lib/python)"
       ${lookahead_python_default})
if(LOOKAHEAD_BUILD_PYTHON AND NOT LOOKAHEAD_PYTHON_AVAILABLE)
  message(FATAL_ERROR "LOOKAHEAD_BUILD_PYTHON is ON but pybind11, or a Python 3 with NumPy and "
                      "its development headers, was not found (bash .ci/install-deps installs them)")
endif()

# Warnings are set per target, on the project's own code only.
function(lookahead_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # GCC 12 reports false -Wrestrict and -Wmaybe-uninitialized positives inside libstdc++ and
  # Eigen at -O2/-O3 (GCC bugs 105329, 105562); they are not in the project's code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-maybe-uninitialized)
  endif()
  if(LOOKAHEAD_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# GCC collects its own garbage while it compiles; the toolkit's files (Eigen's instantiations)
# peak below 2.5 GB of compiler memory, so collecting only above 4 GB saves the collections
# (measured in two rounds over four library batches: 3.5-6 % less compiler CPU; peak memory
# 2.2 GB instead of 1.8 GB for the largest test file). Only for the toolkit's own build, never
# for a project that includes it with add_subdirectory.
if(PROJECT_IS_TOP_LEVEL AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(--param=ggc-min-expand=1000 --param=ggc-min-heapsize=4194304)
endif()

if(LOOKAHEAD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lib)
if(LOOKAHEAD_BUILD_PYTHON)
  add_subdirectory(lib/python)
endif()
# `installable`: every target that `cmake --install` installs (the library, its optional
# components and the Python module, each when configured), so that
# `cmake --build build --target installable && cmake --install build` works on a fresh build
# directory; the targets lookahead_core and lookahead_reporting alone build the library's two
# required layers only.
if(LOOKAHEAD_INSTALL)
  add_custom_target(installable)
  foreach(installed IN ITEMS lookahead_core lookahead_reporting lookahead_expression lookahead_codegen lookahead_cases lookahead_sweep_cases
                             lookahead_sweep_mpi lookahead_python)
    if(TARGET ${installed})
      add_dependencies(installable ${installed})
    endif()
  endforeach()
endif()
if(LOOKAHEAD_BUILD_STUDIES)
  add_subdirectory(studies)
endif()
if(LOOKAHEAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
