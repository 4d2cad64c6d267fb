# Study executables: thin programs that parse flags, build objects by name, run, write results.
add_executable(convergence_table convergence_table.cc)
target_link_libraries(convergence_table PRIVATE lookahead::lookahead)
lookahead_set_warnings(convergence_table)
