# The cross-front-end test of the settings schema (label crossfront): pytest with the module on
# PYTHONPATH and the programs track and sweep named by environment variables. Seconds: the
# case is an expression plant run for 0.05 s.
add_test(NAME crossfront.settings
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_crossfront.py)
set_tests_properties(crossfront.settings PROPERTIES LABELS crossfront TIMEOUT 300
                     ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/lib/python;PYTHONDONTWRITEBYTECODE=1;LOOKAHEAD_TRACK=$<TARGET_FILE:track>;LOOKAHEAD_SWEEP=$<TARGET_FILE:sweep>")
