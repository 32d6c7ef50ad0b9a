add_library(evo_test_harness STATIC harness.cpp)
target_include_directories(evo_test_harness PUBLIC ${CMAKE_SOURCE_DIR})
evo_warnings(evo_test_harness)
# Where the evo binary and the source tree are (the environment may override both).
target_compile_definitions(evo_test_harness PRIVATE EVO_BIN_DEFAULT="$<TARGET_FILE:evo>"
                           EVO_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}")
