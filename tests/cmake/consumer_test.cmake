# The installed package, used as another project would: cmake -P this script with -DSTEP=...
#   install       cmake --install BUILD_DIR --prefix PREFIX (PREFIX emptied first)
#   find_package  configure, build and run the consumer project CONSUMER_DIR against PREFIX
#                 (-DCMAKE_PREFIX_PATH=PREFIX) in WORK_DIR/find_package
#   pkg_config    compile CONSUMER_DIR/main.cc by hand with `pkg-config --cflags --libs lookahead`
#                 (PKG_CONFIG_PATH=PREFIX/lib*/pkgconfig), then run it
# Other variables: BUILD_TYPE, CXX_COMPILER, CXX_COMPILER_LAUNCHER (may be empty), PKG_CONFIG,
# PKG_CONFIG_PACKAGE (default lookahead; lookahead-expression for the expression consumer).
cmake_minimum_required(VERSION 3.21)

function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "consumer_test (${STEP}): failed with status ${status}: ${command}")
  endif()
endfunction()

if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${PREFIX})
  run_step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX})
elseif(STEP STREQUAL "find_package")
  set(consumer_build ${WORK_DIR}/find_package)
  file(REMOVE_RECURSE ${consumer_build})
  set(launcher "")
  if(CXX_COMPILER_LAUNCHER)
    set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_COMPILER_LAUNCHER})
  endif()
  run_step(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer_build} -DCMAKE_PREFIX_PATH=${PREFIX}
           -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${launcher})
  run_step(${CMAKE_COMMAND} --build ${consumer_build})
  run_step(${consumer_build}/consumer)
elseif(STEP STREQUAL "pkg_config")
  if(NOT PKG_CONFIG_PACKAGE)
    set(PKG_CONFIG_PACKAGE lookahead)
  endif()
  file(GLOB pkgconfig_dirs ${PREFIX}/lib*/pkgconfig)
  if(NOT pkgconfig_dirs)
    message(FATAL_ERROR "consumer_test (pkg_config): no lib*/pkgconfig under ${PREFIX}")
  endif()
  set(ENV{PKG_CONFIG_PATH} "${pkgconfig_dirs}")
  execute_process(COMMAND ${PKG_CONFIG} --cflags --libs ${PKG_CONFIG_PACKAGE}
                  RESULT_VARIABLE status
                  OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR
            "consumer_test (pkg_config): pkg-config --cflags --libs ${PKG_CONFIG_PACKAGE} failed")
  endif()
  message(STATUS "pkg-config --cflags --libs ${PKG_CONFIG_PACKAGE}: ${flags}")
  separate_arguments(flags UNIX_COMMAND "${flags}")
  set(work ${WORK_DIR}/pkg_config)
  file(REMOVE_RECURSE ${work})
  file(MAKE_DIRECTORY ${work})
  # The source first, the libraries after it, as a hand-written link line must have them.
  run_step(${CXX_COMPILER_LAUNCHER} ${CXX_COMPILER} -O2 ${CONSUMER_DIR}/main.cc ${flags}
           -o ${work}/consumer)
  run_step(${work}/consumer)
else()
  message(FATAL_ERROR "consumer_test: unknown STEP '${STEP}'")
endif()
