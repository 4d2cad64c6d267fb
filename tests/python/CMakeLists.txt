# The Python module's pytest suite (label python): one CTest test per file, run by the
# interpreter the module was built for, with PYTHONPATH set to the build's module directory.
# The tests that compare with a study's numbers run the study executable named by
# LOOKAHEAD_PENDULUM_SINE (set when the studies are built).
set(lookahead_python_test_files
  test_pendulum_sine test_lti test_python_plant test_errors test_threads test_analysis
  test_docstrings test_scripts test_interruption)
set(lookahead_python_environment
  "PYTHONPATH=${PROJECT_BINARY_DIR}/lib/python"
  "PYTHONDONTWRITEBYTECODE=1"
  "MPLBACKEND=Agg"
  "LOOKAHEAD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
if(TARGET lookahead_expression)
  list(APPEND lookahead_python_test_files test_expression)
endif()
if(TARGET lookahead_cases)
  list(APPEND lookahead_python_test_files test_cases)
endif()
if(TARGET lookahead_codegen AND TARGET lookahead_cases)
  list(APPEND lookahead_python_test_files test_codegen)
endif()
if(TARGET lookahead_nmpc AND TARGET lookahead_cases)
  list(APPEND lookahead_python_test_files test_nmpc)
endif()
if(TARGET pendulum_sine)
  list(APPEND lookahead_python_environment "LOOKAHEAD_PENDULUM_SINE=$<TARGET_FILE:pendulum_sine>")
endif()
foreach(name IN LISTS lookahead_python_test_files)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py)
  set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 600
                       ENVIRONMENT "${lookahead_python_environment}")
endforeach()

# The tutorial notebook (studies/python/tutorial.ipynb, outputs stripped in git) executed cell by
# cell with nbclient, when the case files are built (it runs one).
if(TARGET lookahead_cases)
  add_test(NAME python.tutorial_notebook
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_notebook.py
                   ${PROJECT_SOURCE_DIR}/studies/python/tutorial.ipynb)
  set_tests_properties(python.tutorial_notebook PROPERTIES LABELS python TIMEOUT 600
                       ENVIRONMENT "${lookahead_python_environment};PYDEVD_DISABLE_FILE_VALIDATION=1")
endif()

# cmake --install puts the module into the prefix's site-packages directory: installed into a
# prefix under the build directory (the python component alone) and imported from there, from
# another working directory.
if(LOOKAHEAD_INSTALL)
  set(prefix ${PROJECT_BINARY_DIR}/python-install-test)
  set(site ${prefix}/${LOOKAHEAD_PYTHON_INSTALL_DIR})
  add_test(NAME python.install
           COMMAND sh -c "rm -rf '${prefix}' && '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --component python --prefix '${prefix}' > /dev/null && cd / && PYTHONPATH='${site}' '${Python3_EXECUTABLE}' -c \"import lookahead, sys; print(lookahead.__file__); sys.exit(0 if lookahead.__file__.startswith('${site}/') else 1)\"")
  set_tests_properties(python.install PROPERTIES LABELS python TIMEOUT 300)
endif()

# `pip install .` into a fresh virtual environment (heavy: the in-tree backend builds the library
# and the module anew under build/pip-<tag> of the source tree).
if(LOOKAHEAD_HEAVY_TESTS)
  add_test(NAME python.pip_install
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/pip_install_test.sh ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/pip-install-test)
  set_tests_properties(python.pip_install PROPERTIES LABELS "heavy;python" TIMEOUT 1800)
endif()
