# Load test: the coordinator under hundreds of churning worker participants.
# evo_swarm: many workers (threads, one DDS participant each) in one process.
add_executable(evo_swarm swarm.cpp)
target_link_libraries(evo_swarm PRIVATE evo_worker evo_sim)
evo_warnings(evo_swarm)

# load_bench: evo coordinator + evo_swarm processes; prints CPU, memory, tasks/s, discovery.
add_executable(load_bench load_bench.cpp)
target_compile_definitions(load_bench PRIVATE
  EVO_BIN_DEFAULT="$<TARGET_FILE:evo>"
  EVO_SWARM_DEFAULT="$<TARGET_FILE:evo_swarm>"
  EVO_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
target_include_directories(load_bench PRIVATE ${PROJECT_SOURCE_DIR})  # bench/support/
add_dependencies(load_bench evo evo_swarm)
evo_warnings(load_bench)

# The load test in CTest: 200 workers join, leave and are killed; the job must be exact.
add_test(NAME load.TwoHundredChurningWorkersFinishTheJobExactly
         COMMAND load_bench --quick --check)
set_tests_properties(load.TwoHundredChurningWorkersFinishTheJobExactly PROPERTIES
                     TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT "EVO_DDS_DOMAIN=223")

# The same on two coordinator shards, each discovering only its own half of the workers.
add_test(NAME load.TwoHundredChurningWorkersOnTwoShardsFinishTheJobExactly
         COMMAND load_bench --quick --shards 2 --check)
set_tests_properties(load.TwoHundredChurningWorkersOnTwoShardsFinishTheJobExactly PROPERTIES
                     TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT "EVO_DDS_DOMAIN=224")
