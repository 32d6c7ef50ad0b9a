# biped_bench: ODE steps/s and microseconds per step of the Paper II and III bipeds under
# random direction commands, dWorldStep against dWorldQuickStep, and the collision share.
add_executable(biped_bench biped_bench.cpp)
target_link_libraries(biped_bench PRIVATE evo_sim)
target_compile_definitions(biped_bench PRIVATE EVO_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
evo_warnings(biped_bench)
