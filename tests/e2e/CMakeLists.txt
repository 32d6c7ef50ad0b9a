# End-to-end tests: real evo processes over real Cyclone DDS on loopback.
evo_test(island_model_e2e_test island_model_e2e_test.cpp)
target_link_libraries(island_model_e2e_test PRIVATE evo_test_harness evo_proto)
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

evo_test(secure_mode_e2e_test secure_mode_e2e_test.cpp)
target_link_libraries(secure_mode_e2e_test PRIVATE evo_test_harness evo_transport)
add_dependencies(secure_mode_e2e_test evo)

evo_test(report_e2e_test report_e2e_test.cpp)
target_link_libraries(report_e2e_test PRIVATE evo_test_harness)
add_dependencies(report_e2e_test evo)

evo_test(cpg_signal_e2e_test cpg_signal_e2e_test.cpp)
target_link_libraries(cpg_signal_e2e_test PRIVATE evo_test_harness)
add_dependencies(cpg_signal_e2e_test evo)

evo_test(gait_kondo17_e2e_test gait_kondo17_e2e_test.cpp)
target_link_libraries(gait_kondo17_e2e_test PRIVATE evo_test_harness)
add_dependencies(gait_kondo17_e2e_test evo)

evo_test(shards_e2e_test shards_e2e_test.cpp)
target_link_libraries(shards_e2e_test PRIVATE evo_test_harness)
add_dependencies(shards_e2e_test evo)

evo_test(operator_e2e_test operator_e2e_test.cpp)
target_link_libraries(operator_e2e_test PRIVATE evo_test_harness)
add_dependencies(operator_e2e_test evo)

evo_test(seeded_resume_e2e_test seeded_resume_e2e_test.cpp)
target_link_libraries(seeded_resume_e2e_test PRIVATE evo_test_harness evo_proto evo_jobfile)
add_dependencies(seeded_resume_e2e_test evo)

evo_test(reuse_e2e_test reuse_e2e_test.cpp)
target_link_libraries(reuse_e2e_test PRIVATE evo_test_harness evo_proto evo_jobfile)
add_dependencies(reuse_e2e_test evo)

# Problem plugins over DDS, and the installed SDK building the example plugin out of tree.
evo_test(plugin_e2e_test plugin_e2e_test.cpp)
target_link_libraries(plugin_e2e_test PRIVATE evo_test_harness)
add_dependencies(plugin_e2e_test evo rosenbrock test_plugin_misbehaving4)
target_compile_definitions(plugin_e2e_test PRIVATE
  EVO_TEST_ROSENBROCK="$<TARGET_FILE:rosenbrock>" EVO_TEST_BUILD_DIR="${CMAKE_BINARY_DIR}"
  EVO_TEST_MISBEHAVING4="$<TARGET_FILE:test_plugin_misbehaving4>")

# The external problem: Python evaluators (the examples and faulty ones) under `evo run`.
evo_test(external_e2e_test external_e2e_test.cpp)
target_link_libraries(external_e2e_test PRIVATE evo_test_harness)
add_dependencies(external_e2e_test evo)

evo_test(examples_e2e_test examples_e2e_test.cpp)
target_link_libraries(examples_e2e_test PRIVATE evo_test_harness)
add_dependencies(examples_e2e_test evo)

# Run folders never mix runs: refused, --overwrite, --restartable.
evo_test(run_folder_e2e_test run_folder_e2e_test.cpp)
target_link_libraries(run_folder_e2e_test PRIVATE evo_test_harness)
add_dependencies(run_folder_e2e_test evo)

# The command-line conventions (help, version, log level, no local workers, result line,
# finding jobs without DDS settings).
evo_test(cli_e2e_test cli_e2e_test.cpp)
target_link_libraries(cli_e2e_test PRIVATE evo_test_harness)
add_dependencies(cli_e2e_test evo)

evo_test(staged_experiment_e2e_test staged_experiment_e2e_test.cpp)
target_link_libraries(staged_experiment_e2e_test PRIVATE evo_test_harness evo_proto)
add_dependencies(staged_experiment_e2e_test evo)

evo_test(bad_input_e2e_test bad_input_e2e_test.cpp)
target_link_libraries(bad_input_e2e_test PRIVATE evo_test_harness)
target_compile_definitions(bad_input_e2e_test PRIVATE EVO_BIN_DEFAULT="$<TARGET_FILE:evo>")
add_dependencies(bad_input_e2e_test evo)
