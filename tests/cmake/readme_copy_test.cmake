# The README's copies of files, kept true: cmake -DREADME=... -DSOURCE_DIR=... -P this script.
# A line `<!-- copy-of: <path> -->` in README.md, followed by a fenced block (```lang ... ```),
# says the block is the file <path> (relative to SOURCE_DIR); the block must equal the file
# byte for byte. Fails when a copy differs, is not fenced, or when there is no copy at all.
cmake_minimum_required(VERSION 3.21)

# Whole-file strings only: CMake lists would split the C++ source at every ';'.
file(READ ${README} readme)
string(REGEX MATCHALL "<!-- copy-of: [^ ]+ -->" markers "${readme}")
if(NOT markers)
  message(FATAL_ERROR "README: no `<!-- copy-of: ... -->` line found")
endif()
foreach(marker IN LISTS markers)
  string(REGEX REPLACE "<!-- copy-of: ([^ ]+) -->" "\\1" path "${marker}")
  string(FIND "${readme}" "${marker}\n" start)
  string(LENGTH "${marker}\n" marker_length)
  math(EXPR start "${start} + ${marker_length}")
  string(SUBSTRING "${readme}" ${start} -1 rest)
  if(NOT rest MATCHES "^```[a-z]*\n")
    message(FATAL_ERROR "README: the copy of ${path} must start with a fence line")
  endif()
  string(LENGTH "${CMAKE_MATCH_0}" fence_length)
  string(SUBSTRING "${rest}" ${fence_length} -1 rest)
  string(FIND "${rest}" "\n```\n" end)
  if(end LESS 0)
    message(FATAL_ERROR "README: the copy of ${path} is not closed by a fence line")
  endif()
  math(EXPR end "${end} + 1")
  string(SUBSTRING "${rest}" 0 ${end} copy)
  file(READ ${SOURCE_DIR}/${path} original)
  if(NOT copy STREQUAL original)
    message(FATAL_ERROR "README: the copy of ${path} differs from the file; paste the file "
                        "between the fences again")
  endif()
  message(STATUS "README: the copy of ${path} equals the file")
endforeach()
