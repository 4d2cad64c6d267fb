# The API reference (target docs): Doxygen renders the public headers lib/include/lookahead/**.h
# and the generated version.h to HTML in build/docs/html, with lib/docs/mainpage.md as its index
# page (settings: lib/docs/Doxyfile.in; no Graphviz). Included from lib/CMakeLists.txt; ON by
# default when Doxygen is found (Debian doxygen) for the top-level project, so that a project
# including the toolkit with add_subdirectory gets no target named docs.
find_package(Doxygen QUIET)
set(lookahead_docs_default OFF)
if(DOXYGEN_FOUND AND PROJECT_IS_TOP_LEVEL)
  set(lookahead_docs_default ON)
endif()
option(LOOKAHEAD_BUILD_DOCS "Add the target docs (the API reference, needs Doxygen)"
       ${lookahead_docs_default})
if(LOOKAHEAD_BUILD_DOCS)
  if(NOT DOXYGEN_FOUND)
    message(FATAL_ERROR "LOOKAHEAD_BUILD_DOCS is ON but Doxygen was not found: install "
                        "doxygen, or set it OFF")
  endif()
  set(LOOKAHEAD_DOCS_OUTPUT ${PROJECT_BINARY_DIR}/docs)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/../docs/Doxyfile.in ${LOOKAHEAD_DOCS_OUTPUT}/Doxyfile
                 @ONLY)
  # Read by the test docs.doxygen (tests/CMakeLists.txt): the same settings, failing on warnings.
  configure_file(${CMAKE_CURRENT_LIST_DIR}/../docs/Doxyfile.check.in
                 ${LOOKAHEAD_DOCS_OUTPUT}/Doxyfile.check @ONLY)
  file(GLOB_RECURSE lookahead_public_headers CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_LIST_DIR}/../include/lookahead/*.h)
  add_custom_command(
    OUTPUT ${LOOKAHEAD_DOCS_OUTPUT}/html/index.html
    COMMAND Doxygen::doxygen ${LOOKAHEAD_DOCS_OUTPUT}/Doxyfile
    DEPENDS ${lookahead_public_headers} ${CMAKE_CURRENT_LIST_DIR}/../docs/mainpage.md
            ${LOOKAHEAD_DOCS_OUTPUT}/Doxyfile ${PROJECT_BINARY_DIR}/lib/include/lookahead/version.h
    COMMENT "Rendering the API reference to ${LOOKAHEAD_DOCS_OUTPUT}/html"
    VERBATIM)
  add_custom_target(docs DEPENDS ${LOOKAHEAD_DOCS_OUTPUT}/html/index.html)
endif()
