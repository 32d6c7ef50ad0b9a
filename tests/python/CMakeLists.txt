# python/evo_evaluator.py, unit-tested with the system Python's unittest (stdlib only).
add_test(NAME python_evo_evaluator_test
         COMMAND /usr/bin/python3 -m unittest -v test_evo_evaluator
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_evo_evaluator_test PROPERTIES
                     ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/python" TIMEOUT 60)
