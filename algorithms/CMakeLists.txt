# Pure evolution: genomes, operators, engines, migration. No DDS, no ODE, no I/O.
file(GLOB_RECURSE EVO_ALGORITHMS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_algorithms ${EVO_SDK_LIBRARY_TYPE} ${EVO_ALGORITHMS_SOURCES})
target_link_libraries(evo_algorithms PUBLIC evo_proto Eigen3::Eigen)
evo_warnings(evo_algorithms)
evo_sdk_library(evo_algorithms)
