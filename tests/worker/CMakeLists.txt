# The worker's operator evaluator (Papers I and VII: a person evaluates on the robot).
evo_test(operator_evaluator_test operator_evaluator_test.cpp)
target_link_libraries(operator_evaluator_test PRIVATE evo_worker)
