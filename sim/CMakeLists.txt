# Problems (genome -> behaviour -> fitness) and, later, the ODE worlds they simulate.
file(GLOB_RECURSE EVO_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_sim STATIC ${EVO_SIM_SOURCES})
target_compile_definitions(evo_sim PUBLIC dDOUBLE)
target_link_libraries(evo_sim PUBLIC evo_algorithms PkgConfig::ODE)
evo_warnings(evo_sim)
