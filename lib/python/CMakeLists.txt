# The Python module `lookahead` (pybind11): a thin layer over the library's objects, one binding
# file per area. Built into <build>/lib/python, so that PYTHONPATH=build/lib/python python3 -c
# "import lookahead" works after the build, and installed into the prefix's site-packages
# directory (LOOKAHEAD_PYTHON_INSTALL_DIR, relative to the install prefix).
pybind11_add_module(lookahead_python MODULE NO_EXTRAS
  module.cc
  conversions.cc
  interruption.cc
  errors.cc
  plants.cc
  python_plant.cc
  prediction.cc
  control.cc
  simulation.cc
  analysis.cc
  case_keywords.cc
)
set_target_properties(lookahead_python PROPERTIES
  OUTPUT_NAME lookahead
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/python)
target_include_directories(lookahead_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lookahead_python PRIVATE lookahead::lookahead)
lookahead_set_warnings(lookahead_python)
# Unity build in batches of 6 (two translation units, one per core): pybind11's and Eigen's
# headers, about 8 s of CPU per file, are parsed once per batch instead of once per file. The
# files' anonymous-namespace names are distinct for it.
set_target_properties(lookahead_python PROPERTIES UNITY_BUILD ${LOOKAHEAD_UNITY_BUILD}
                                                  UNITY_BUILD_BATCH_SIZE 6)
# Expression plants (lookahead::expression, GiNaC and muParser) and case files
# (lookahead::cases, toml++) when the build has them.
if(TARGET lookahead_expression)
  target_sources(lookahead_python PRIVATE expression.cc)
  target_link_libraries(lookahead_python PRIVATE lookahead::expression)
  target_compile_definitions(lookahead_python PRIVATE LOOKAHEAD_PYTHON_EXPRESSIONS)
endif()
if(TARGET lookahead_cases)
  target_sources(lookahead_python PRIVATE cases.cc)
  target_link_libraries(lookahead_python PRIVATE lookahead::cases)
  target_compile_definitions(lookahead_python PRIVATE LOOKAHEAD_PYTHON_CASES)
endif()
# A sweep point of a case file (run_sweep_point, lookahead::sweep_cases).
if(TARGET lookahead_sweep_cases)
  target_link_libraries(lookahead_python PRIVATE lookahead::sweep_cases)
  target_compile_definitions(lookahead_python PRIVATE LOOKAHEAD_PYTHON_SWEEP)
endif()
if(TARGET lookahead_cases AND TARGET lookahead_codegen)
  target_link_libraries(lookahead_python PRIVATE lookahead::codegen)
  target_compile_definitions(lookahead_python PRIVATE LOOKAHEAD_PYTHON_CODEGEN)
endif()
if(TARGET lookahead_nmpc)
  target_sources(lookahead_python PRIVATE nmpc.cc)
  target_link_libraries(lookahead_python PRIVATE lookahead::nmpc)
  target_compile_definitions(lookahead_python PRIVATE LOOKAHEAD_PYTHON_NMPC)
endif()
# The bindings convert arguments and call the library, whose numerical code keeps -O3; at -O1
# they compile in less CPU (see lib/python/README.md) and a call costs microseconds either way.
target_compile_options(lookahead_python PRIVATE $<$<CONFIG:Release>:-O1>)
# The library's symbols stay inside the module (no clash with another module linking it).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  target_link_options(lookahead_python PRIVATE -Wl,--exclude-libs,ALL)
endif()

# A static library linked into a shared module must be position-independent code. Without
# semantic interposition the compiler still inlines and specialises the library's own
# functions as it does for position-dependent code, so the C++ programs are not slowed.
foreach(library IN ITEMS lookahead_core lookahead_reporting lookahead_expression lookahead_codegen lookahead_cases lookahead_sweep_cases lookahead_nmpc)
  if(TARGET ${library})
    set_target_properties(${library} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${library} PRIVATE -fno-semantic-interposition)
    endif()
  endif()
endforeach()

if(LOOKAHEAD_INSTALL)
  # The interpreter's own platlib directory (its default sysconfig scheme, as Python3_SITEARCH
  # but as Python itself reports it) relative to the install prefix when it lies inside it:
  # Debian's python3 with the default prefix /usr/local gives lib/python3.11/dist-packages, a
  # directory on its sys.path. Otherwise the platlib path of the posix_prefix scheme for a
  # prefix, lib/python3.X/site-packages.
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" -c
            "import sysconfig; print(sysconfig.get_path('platlib'))"
    OUTPUT_VARIABLE lookahead_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  file(RELATIVE_PATH lookahead_platlib_relative "${CMAKE_INSTALL_PREFIX}" "${lookahead_platlib}")
  if(lookahead_platlib AND NOT lookahead_platlib_relative MATCHES "^\\.\\.")
    set(lookahead_python_install_default "${lookahead_platlib_relative}")
  else()
    execute_process(
      COMMAND "${Python3_EXECUTABLE}" -c
              "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
      OUTPUT_VARIABLE lookahead_python_install_default OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  set(LOOKAHEAD_PYTHON_INSTALL_DIR "${lookahead_python_install_default}" CACHE STRING
      "Where cmake --install puts the Python module, relative to the install prefix")
  install(TARGETS lookahead_python COMPONENT python
          LIBRARY DESTINATION ${LOOKAHEAD_PYTHON_INSTALL_DIR})
endif()
