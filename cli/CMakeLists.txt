# The evo command.
file(GLOB EVO_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(evo ${EVO_CLI_SOURCES})
target_link_libraries(evo PRIVATE evo_coordinator evo_worker evo_sim)
evo_warnings(evo)
