# Typed publish/subscribe of protobuf messages over Cyclone DDS. The only layer that sees DDS.
file(GLOB EVO_TRANSPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_transport STATIC ${EVO_TRANSPORT_SOURCES})
target_link_libraries(evo_transport PUBLIC evo_proto evo_envelope CycloneDDS::ddsc spdlog::spdlog
                      Threads::Threads)
evo_warnings(evo_transport)
