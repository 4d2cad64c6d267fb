# Study executables: thin programs that parse flags, build objects by name, run, write results.
find_package(CLI11 CONFIG REQUIRED)

# lookahead_add_study(<name>): studies/<name>.cc -> executable <name>
function(lookahead_add_study name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE lookahead::lookahead CLI11::CLI11)
  lookahead_set_warnings(${name})
endfunction()

lookahead_add_study(convergence_table)
