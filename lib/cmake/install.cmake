# Install rules of the library: headers, the library, a CMake package (lookaheadConfig.cmake,
# lookaheadConfigVersion.cmake, lookaheadTargets.cmake with the namespace lookahead::) and a
# pkg-config file lookahead.pc. Included from lib/CMakeLists.txt when LOOKAHEAD_INSTALL is ON.
include(CMakePackageConfigHelpers)

set(LOOKAHEAD_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lookahead)

# The layers (lookahead::core, lookahead::reporting) and lookahead::lookahead, which links both.
install(TARGETS lookahead_core lookahead_reporting lookahead EXPORT lookaheadTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# lookahead::expression (when built) joins the same export set: its static library names the
# core and, as link-only dependencies, GiNaC and muParser, which the config finds again.
if(TARGET lookahead_expression)
  install(TARGETS lookahead_expression EXPORT lookaheadTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(LOOKAHEAD_EXPRESSION_HEADERS_EXCLUDE "")
else()
  set(LOOKAHEAD_EXPRESSION_HEADERS_EXCLUDE PATTERN expression EXCLUDE PATTERN codegen EXCLUDE)
endif()
# lookahead::cases, lookahead::sweep_cases, lookahead::sweep_mpi and lookahead::nmpc (when
# built) join it too: their static libraries name toml++, MPI and IPOPT as link-only
# dependencies, which the config finds again; lookahead::cases also names lookahead::expression
# when it was built with it.
foreach(component codegen cases sweep_cases sweep_mpi nmpc)
  if(TARGET lookahead_${component})
    install(TARGETS lookahead_${component} EXPORT lookaheadTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/lookahead
                  ${CMAKE_CURRENT_BINARY_DIR}/include/lookahead
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" ${LOOKAHEAD_EXPRESSION_HEADERS_EXCLUDE})
install(EXPORT lookaheadTargets NAMESPACE lookahead::
        DESTINATION ${LOOKAHEAD_CMAKE_INSTALL_DIR})

# The config finds every dependency the exported target names, with the versions required
# here; SUNDIALS too, since a static liblookahead_core passes its SUNDIALS libraries on to the link.
if(TARGET lookahead_expression)
  set(LOOKAHEAD_CONFIG_WITH_EXPRESSION ON)
else()
  set(LOOKAHEAD_CONFIG_WITH_EXPRESSION OFF)
endif()
# The components this package has, for find_package(lookahead COMPONENTS ...).
set(LOOKAHEAD_CONFIG_COMPONENTS "")
foreach(component expression codegen cases sweep_cases sweep_mpi nmpc)
  if(TARGET lookahead_${component})
    list(APPEND LOOKAHEAD_CONFIG_COMPONENTS ${component})
  endif()
endforeach()
if(TARGET lookahead_sweep_mpi)
  set(LOOKAHEAD_CONFIG_WITH_MPI ON)
else()
  set(LOOKAHEAD_CONFIG_WITH_MPI OFF)
endif()
if(TARGET lookahead_nmpc)
  set(LOOKAHEAD_CONFIG_WITH_NMPC ON)
else()
  set(LOOKAHEAD_CONFIG_WITH_NMPC OFF)
endif()
if(TARGET lookahead_cases)
  set(LOOKAHEAD_CONFIG_WITH_CASES ON)
else()
  set(LOOKAHEAD_CONFIG_WITH_CASES OFF)
endif()
configure_package_config_file(cmake/lookaheadConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/lookaheadConfig.cmake
                              INSTALL_DESTINATION ${LOOKAHEAD_CMAKE_INSTALL_DIR})
# 0.x: a minor version may break the interface, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lookaheadConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lookaheadConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/lookaheadConfigVersion.cmake
        DESTINATION ${LOOKAHEAD_CMAKE_INSTALL_DIR})

# pkg-config: paths relative to the .pc file, so the prefix can be chosen at install time
# (cmake --install --prefix P). The SUNDIALS libraries are listed by name from their imported
# targets; with a static library they belong in Libs, with a shared one in Libs.private.
set(LOOKAHEAD_PC_SUNDIALS_LIBS "")
set(LOOKAHEAD_PC_SUNDIALS_DIRS "")
foreach(component cvodes nvecserial sunmatrixdense sunlinsoldense sunnonlinsolnewton
                  sunnonlinsolfixedpoint)
  get_target_property(location SUNDIALS::${component}_shared LOCATION)
  get_filename_component(directory ${location} DIRECTORY)
  get_filename_component(file_name ${location} NAME)
  string(REGEX REPLACE "^lib([^.]+)\\..*$" "\\1" library_name ${file_name})
  list(APPEND LOOKAHEAD_PC_SUNDIALS_LIBS "-l${library_name}")
  if(NOT directory IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
    list(APPEND LOOKAHEAD_PC_SUNDIALS_DIRS "-L${directory}")
  endif()
endforeach()
list(REMOVE_DUPLICATES LOOKAHEAD_PC_SUNDIALS_DIRS)
list(JOIN LOOKAHEAD_PC_SUNDIALS_DIRS " " sundials_dirs)
list(JOIN LOOKAHEAD_PC_SUNDIALS_LIBS " " sundials_libs)
string(STRIP "${sundials_dirs} ${sundials_libs}" sundials_link)
if(BUILD_SHARED_LIBS)
  set(LOOKAHEAD_PC_LIBS "")
  set(LOOKAHEAD_PC_LIBS_PRIVATE "${sundials_link}")
else()
  set(LOOKAHEAD_PC_LIBS "${sundials_link}")
  set(LOOKAHEAD_PC_LIBS_PRIVATE "")
endif()
# Boost has no .pc file: its include directory is named unless it is a system one.
set(LOOKAHEAD_PC_BOOST_CFLAGS "")
get_target_property(boost_include_dirs Boost::headers INTERFACE_INCLUDE_DIRECTORIES)
foreach(directory IN LISTS boost_include_dirs)
  if(NOT directory IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    string(APPEND LOOKAHEAD_PC_BOOST_CFLAGS " -I${directory}")
  endif()
endforeach()
file(RELATIVE_PATH LOOKAHEAD_PC_PREFIX_FROM_PCFILEDIR
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" LOOKAHEAD_PC_PREFIX_FROM_PCFILEDIR
       "${LOOKAHEAD_PC_PREFIX_FROM_PCFILEDIR}")
configure_file(cmake/lookahead.pc.in ${CMAKE_CURRENT_BINARY_DIR}/lookahead.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lookahead.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# lookahead-expression.pc: the expression library on top of lookahead.pc, GiNaC and muParser.
if(TARGET lookahead_expression)
  configure_file(cmake/lookahead-expression.pc.in
                 ${CMAKE_CURRENT_BINARY_DIR}/lookahead-expression.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lookahead-expression.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
