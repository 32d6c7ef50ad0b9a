# Benchmarks: ratios measured in one run.

# dispatch_bench: evaluations/s through the full DDS path (this process as coordinator, `evo
# worker` children) against the same engine calling the problem in-process.
add_executable(dispatch_bench dispatch.cpp)
target_link_libraries(dispatch_bench PRIVATE evo_coordinator evo_sim evo_worker)
target_compile_definitions(dispatch_bench PRIVATE
  EVO_BIN_DEFAULT="$<TARGET_FILE:evo>"
  EVO_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
add_dependencies(dispatch_bench evo)
evo_warnings(dispatch_bench)

# uf_apartment_bench: CPU cost of one uf.apartment evaluation (random SUF genomes and a
# 100 s run), the IR sensing share of a step and the projected Paper V Table I wall time.
add_executable(uf_apartment_bench uf_apartment.cpp)
target_link_libraries(uf_apartment_bench PRIVATE evo_sim)
evo_warnings(uf_apartment_bench)

# Benchmarks of one paper's system each live in their own folder (lgp: the VRM interpreter;
# biped: the ODE bipeds; cpg: the CPG models and biped14; gait: kondo17; load: the
# coordinator under load).
foreach(dir lgp biped cpg gait load sdk)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
