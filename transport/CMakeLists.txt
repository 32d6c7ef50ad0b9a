# Typed publish/subscribe of protobuf messages over Cyclone DDS. The only layer that sees DDS.
file(GLOB EVO_TRANSPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_transport STATIC ${EVO_TRANSPORT_SOURCES})
target_link_libraries(evo_transport PUBLIC evo_proto evo_envelope CycloneDDS::ddsc spdlog::spdlog
                      Threads::Threads)
evo_warnings(evo_transport)

# DDS Security plugins (Debian: libddsc0debian's private folder); secure mode needs them.
find_library(EVO_DDS_SECURITY_AUTH dds_security_auth
             PATH_SUFFIXES libddsc0debian ${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian)
if(EVO_DDS_SECURITY_AUTH)
  get_filename_component(EVO_DDS_SECURITY_PLUGIN_DIR ${EVO_DDS_SECURITY_AUTH} DIRECTORY)
  target_compile_definitions(evo_transport PRIVATE
                             EVO_DDS_SECURITY_PLUGIN_DIR="${EVO_DDS_SECURITY_PLUGIN_DIR}")
  message(STATUS "DDS Security plugins: ${EVO_DDS_SECURITY_PLUGIN_DIR}")
else()
  message(STATUS "DDS Security plugins not found: secure mode needs EVO_DDS_SECURITY_PLUGINS")
endif()
