# Tests of transport/ over real Cyclone DDS in-process on loopback (one domain per process).
evo_test(transport_test transport_test.cpp)
target_link_libraries(transport_test PRIVATE evo_transport)
# Where deploy/cyclonedds-loopback.xml is, for runs outside CTest (EVO_SOURCE_DIR wins).
target_compile_definitions(transport_test PRIVATE EVO_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}")

evo_test(json_text_test json_text_test.cpp)
target_link_libraries(json_text_test PRIVATE evo_transport)
