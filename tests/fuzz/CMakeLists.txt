# libFuzzer targets for every decoder that takes network or file input. Built only in a
# clang build with -DEVO_FUZZ=ON (scripts/fuzz.sh), where all project code is compiled with
# coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer.
#   fuzz_messages    protobuf messages from the DDS topics (+ genome validation, evaluation)
#   fuzz_job_file    job files (text / JSON) and --set overrides
#   fuzz_arena       arena files, built into an ODE scene
#   fuzz_model       robot model files, built into a biped that steps
#   fuzz_checkpoint  checkpoint.pb restored into an island model
#   fuzz_command_line the argv of every command and its --set overrides (nothing run)
foreach(target messages job_file arena model checkpoint command_line)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE evo_jobfile evo_sim evo_algorithms evo_proto)
  if(target STREQUAL "messages")
    target_link_libraries(fuzz_${target} PRIVATE evo_transport)
  endif()
  if(target STREQUAL "command_line")
    # The command-line checks of cli/ (the evo executable itself is not built for fuzzing).
    target_sources(fuzz_${target} PRIVATE ${CMAKE_SOURCE_DIR}/cli/args.cpp
                   ${CMAKE_SOURCE_DIR}/cli/command_line.cpp)
    target_link_libraries(fuzz_${target} PRIVATE evo_coordinator)
  endif()
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  evo_warnings(fuzz_${target})
endforeach()
