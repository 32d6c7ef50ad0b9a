# The evaluation loop: credits, task intake, evaluation, results, heartbeats.
file(GLOB EVO_WORKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_worker STATIC ${EVO_WORKER_SOURCES})
target_link_libraries(evo_worker PUBLIC evo_sim evo_transport)
evo_warnings(evo_worker)
