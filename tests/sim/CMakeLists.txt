# Tests of sim/: the problems (genome -> fitness) and, later, the ODE worlds.
evo_test(bench_problems_test
  problems/bench_sinc_test.cpp
  problems/bench_rastrigin_test.cpp
  problems/bench_cost_test.cpp
  problems/builtin_test.cpp)
target_link_libraries(bench_problems_test PRIVATE evo_sim)

# Paper V's toy problem (Table II).
evo_test(uf_toy_test problems/uf_toy_test.cpp)
target_link_libraries(uf_toy_test PRIVATE evo_sim)

# The ODE simulation layer: world, arena, trajectory, the wheeled robot (Papers IV and V).
evo_test(sim_core_test
  world_test.cpp
  arena_test.cpp
  trajectory_test.cpp
  text_tokens_test.cpp
  robots/wheeled_test.cpp)
target_link_libraries(sim_core_test PRIVATE evo_sim)
target_compile_definitions(sim_core_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")


# Time plots: CSV columns and time-series charts as SVG (sim/time_plot.hpp).
evo_test(time_plot_test time_plot_test.cpp)
target_link_libraries(time_plot_test PRIVATE evo_sim)

# The UF method's controller and the uf.guard / uf.apartment problems (Papers IV and V).
evo_test(uf_robot_test
  controllers/utility_test.cpp
  problems/uf_problems_test.cpp)
target_link_libraries(uf_robot_test PRIVATE evo_sim)

# The articulated robots of Papers II and III: model files, BipedData (motors, sensors,
# energy, falls, determinism, robustness).
evo_test(biped_test
  robots/articulated_model_test.cpp
  robots/biped_test.cpp
  robots/biped_motors_test.cpp
  robots/gait_measures_test.cpp)
target_link_libraries(biped_test PRIVATE evo_sim)
target_compile_definitions(biped_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Papers II and III: the lgp.biped12 / lgp.biped26 problems (controllers, fitness, rules).
evo_test(lgp_biped_test
  problems/lgp_biped12_test.cpp
  problems/lgp_biped26_test.cpp
  problems/lgp_biped_rules_test.cpp)
target_link_libraries(lgp_biped_test PRIVATE evo_sim)

# An episode's stop rules (sim/episode/stop_rules.hpp): each rule's step, their precedence.
evo_test(stop_rules_test problems/stop_rules_test.cpp)
target_link_libraries(stop_rules_test PRIVATE evo_sim)

# The CPG pilot study (thesis §5.4): cpg.oscillation and cpg.signal.
evo_test(cpg_pilot_test problems/cpg_pilot_test.cpp)
target_link_libraries(cpg_pilot_test PRIVATE evo_sim)

# Paper VI's biped14: model, posture supports, joint locking, sensors, hip-ground abort.
evo_test(biped14_test robots/biped14_test.cpp)
target_link_libraries(biped14_test PRIVATE evo_sim)
target_compile_definitions(biped14_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Paper VI: the cpg.biped14 problem.
evo_test(cpg_biped14_test
  problems/cpg_biped14_options_test.cpp
  problems/cpg_biped14_walkers_test.cpp
  problems/cpg_biped14_modulation_test.cpp)
target_link_libraries(cpg_biped14_test PRIVATE evo_sim)

# Paper VII: the kondo17 servo humanoid, its gait playback and the gait.kondo17 problem.
evo_test(gait_kondo17_test
  robots/kondo17_test.cpp
  problems/gait_kondo17_test.cpp
  problems/gait_walk_cache_test.cpp)
target_link_libraries(gait_kondo17_test PRIVATE evo_sim)

# Paper I: the elvina12 servo humanoid and the es.gait problem.
evo_test(es_gait_test
  robots/elvina12_test.cpp
  problems/es_gait_test.cpp)
target_link_libraries(es_gait_test PRIVATE evo_sim)

# Problem plugins (sim/plugins.hpp): the example plugin and plugins that must be refused.
set(EVO_PROTO_IMPORT_DIR ${CMAKE_SOURCE_DIR})
include(${CMAKE_SOURCE_DIR}/cmake/evoPlugin.cmake)
evo_add_problem_plugin(test_plugin_other_version plugins/other_version.cpp)
add_library(test_not_a_plugin MODULE plugins/not_a_plugin.cpp)
foreach(mode 1 2 3 4)
  evo_add_problem_plugin(test_plugin_misbehaving${mode} plugins/misbehaving.cpp)
  target_compile_definitions(test_plugin_misbehaving${mode} PRIVATE EVO_TEST_MODE=${mode})
endforeach()
evo_test(plugins_test plugins_test.cpp)
target_link_libraries(plugins_test PRIVATE evo_sim)
add_dependencies(plugins_test rosenbrock pendulum test_plugin_other_version test_not_a_plugin
                 test_plugin_misbehaving1 test_plugin_misbehaving2 test_plugin_misbehaving3
                 test_plugin_misbehaving4)
target_compile_definitions(plugins_test PRIVATE
  EVO_TEST_ROSENBROCK="$<TARGET_FILE:rosenbrock>"
  EVO_TEST_PENDULUM="$<TARGET_FILE:pendulum>"
  EVO_TEST_OTHER_VERSION="$<TARGET_FILE:test_plugin_other_version>"
  EVO_TEST_NOT_A_PLUGIN="$<TARGET_FILE:test_not_a_plugin>"
  EVO_TEST_MISBEHAVING="$<TARGET_FILE_DIR:test_plugin_misbehaving1>/libtest_plugin_misbehaving")

# The external problem with real child processes: Python evaluators written by the tests.
evo_test(external_problem_test problems/external_test.cpp)
target_link_libraries(external_problem_test PRIVATE evo_sim evo_test_harness)
