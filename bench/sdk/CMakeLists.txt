# sdk_bench: a plugin's problem against the same code compiled in, an external (Python)
# evaluator against the plugin, and a trivial Python evaluator through one DDS worker.
add_executable(sdk_bench sdk_bench.cpp)
target_link_libraries(sdk_bench PRIVATE evo_sim)
target_compile_definitions(sdk_bench PRIVATE EVO_BENCH_ROSENBROCK="$<TARGET_FILE:rosenbrock>"
                           EVO_BIN_DEFAULT="$<TARGET_FILE:evo>")
add_dependencies(sdk_bench rosenbrock evo)
evo_warnings(sdk_bench)
