# Finds what the Python module needs (lib/python): a Python 3 interpreter that imports NumPy,
# its development headers and pybind11. Sets LOOKAHEAD_PYTHON_AVAILABLE (ON when all are found)
# for the default of LOOKAHEAD_BUILD_PYTHON.
#
# The interpreter is Python3_EXECUTABLE when given; otherwise the first python3 on PATH that
# imports NumPy, so that a python3 of pyenv or of a virtual environment without NumPy, found
# first on PATH, is passed over for the one Debian's python3-numpy belongs to.
set(LOOKAHEAD_PYTHON_AVAILABLE OFF)
if(NOT Python3_EXECUTABLE)
  string(REPLACE ":" ";" lookahead_path_directories "$ENV{PATH}")
  foreach(directory IN LISTS lookahead_path_directories)
    if(NOT EXISTS "${directory}/python3")
      continue()
    endif()
    execute_process(COMMAND "${directory}/python3" -c "import numpy"
                    RESULT_VARIABLE lookahead_numpy_status OUTPUT_QUIET ERROR_QUIET)
    if(lookahead_numpy_status EQUAL 0)
      set(Python3_EXECUTABLE "${directory}/python3" CACHE FILEPATH
          "The Python 3 interpreter the module lookahead is built for")
      break()
    endif()
  endforeach()
endif()
if(Python3_EXECUTABLE)
  find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
      set(LOOKAHEAD_PYTHON_AVAILABLE ON)
    endif()
  endif()
endif()
