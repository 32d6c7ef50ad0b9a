# Unit tests of algorithms/, mirroring its tree.
set(EVO_ALGORITHM_TESTS
  rng_test:rng_test.cpp
  hash_test:hash_test.cpp
  migration_test:migration_test.cpp
  topology_test:topology_test.cpp
  island_model_test:island_model_test.cpp
  vector_test:representations/vector_test.cpp
  utility_test:representations/utility_test.cpp
  utility_operators_test:representations/utility_operators_test.cpp
  gait_test:representations/gait_test.cpp
  seeded_test:representations/seeded_test.cpp
  utility_set_test:uf/utility_set_test.cpp
  terms_test:uf/terms_test.cpp
  steady_state_test:engines/steady_state_test.cpp
  generational_test:engines/generational_test.cpp
  ring_test:topologies/ring_test.cpp
  torus_test:topologies/torus_test.cpp
  random_k_test:topologies/random_k_test.cpp
  vrm_test:lgp/vrm_test.cpp
  lgp_operators_test:lgp/operators_test.cpp
  lgp_representation_test:lgp/lgp_representation_test.cpp
  cpg_models_test:cpg/models_test.cpp
  cpg_network_genome_test:cpg/network_genome_test.cpp
  cpg_paper6_network_test:cpg/paper6_network_test.cpp
  cpg_gait_schedule_test:cpg/gait_schedule_test.cpp
  field_path_test:field_path_test.cpp)
foreach(entry ${EVO_ALGORITHM_TESTS})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 source)
  evo_test(${name} ${source})
  target_link_libraries(${name} PRIVATE evo_algorithms)
endforeach()

# Typed parameters (algorithms/params.hpp) on a test message that uses every option.
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/tests/algorithms/params/params_test.pb.cc
         ${CMAKE_BINARY_DIR}/tests/algorithms/params/params_test.pb.h
  COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR} -I ${CMAKE_SOURCE_DIR}
          ${CMAKE_SOURCE_DIR}/tests/algorithms/params/params_test.proto
  DEPENDS ${CMAKE_SOURCE_DIR}/tests/algorithms/params/params_test.proto protobuf::protoc
  VERBATIM)
evo_test(params_test params/params_test.cpp
         ${CMAKE_BINARY_DIR}/tests/algorithms/params/params_test.pb.cc)
target_link_libraries(params_test PRIVATE evo_algorithms)
