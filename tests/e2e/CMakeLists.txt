# End-to-end tests: real evo processes over real Cyclone DDS on loopback.
evo_test(island_model_e2e_test island_model_e2e_test.cpp)
target_link_libraries(island_model_e2e_test PRIVATE evo_test_harness)
add_dependencies(island_model_e2e_test evo)

evo_test(replay_e2e_test replay_e2e_test.cpp)
target_link_libraries(replay_e2e_test PRIVATE evo_test_harness)
add_dependencies(replay_e2e_test evo)

evo_test(experiment_e2e_test experiment_e2e_test.cpp)
target_link_libraries(experiment_e2e_test PRIVATE evo_test_harness)
add_dependencies(experiment_e2e_test evo)

evo_test(lgp_biped_e2e_test lgp_biped_e2e_test.cpp)
target_link_libraries(lgp_biped_e2e_test PRIVATE evo_test_harness)
add_dependencies(lgp_biped_e2e_test evo)

evo_test(gait_kondo17_e2e_test gait_kondo17_e2e_test.cpp)
target_link_libraries(gait_kondo17_e2e_test PRIVATE evo_test_harness)
add_dependencies(gait_kondo17_e2e_test evo)
