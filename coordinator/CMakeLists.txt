# The runtime around the demes: dispatch, leases, migration events, checkpoints, run folder.
add_library(evo_jobfile STATIC job_file.cpp job_override.cpp genome_file.cpp checkpoint_file.cpp)
target_link_libraries(evo_jobfile PUBLIC evo_algorithms spdlog::spdlog)
evo_warnings(evo_jobfile)

file(GLOB EVO_COORDINATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM EVO_COORDINATOR_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/job_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/job_override.cpp ${CMAKE_CURRENT_SOURCE_DIR}/genome_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_file.cpp)
add_library(evo_coordinator STATIC ${EVO_COORDINATOR_SOURCES})
target_link_libraries(evo_coordinator PUBLIC evo_algorithms evo_transport evo_jobfile)
evo_warnings(evo_coordinator)
