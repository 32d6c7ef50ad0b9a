# Tests of sim/: the problems (genome -> fitness) and, later, the ODE worlds.
evo_test(bench_problems_test
  problems/bench_sinc_test.cpp
  problems/bench_rastrigin_test.cpp
  problems/bench_cost_test.cpp
  problems/builtin_test.cpp)
target_link_libraries(bench_problems_test PRIVATE evo_sim)
