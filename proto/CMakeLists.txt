# The wire: protobuf messages and the one DDS envelope type.
# protoc runs from the source root so that every file is known as "proto/x.proto", the name
# the imports use; generated headers are included as "proto/x.pb.h".
set(EVO_PROTOS evo algorithms checkpoint)
set(EVO_PROTO_SOURCES)
foreach(name ${EVO_PROTOS})
  set(out ${CMAKE_BINARY_DIR}/proto/${name}.pb.cc ${CMAKE_BINARY_DIR}/proto/${name}.pb.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR} -I ${CMAKE_SOURCE_DIR}
            ${CMAKE_SOURCE_DIR}/proto/${name}.proto
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.proto protobuf::protoc
    COMMENT "protoc proto/${name}.proto"
    VERBATIM)
  list(APPEND EVO_PROTO_SOURCES ${out})
endforeach()
add_custom_target(evo_proto_generated DEPENDS ${EVO_PROTO_SOURCES})
add_library(evo_proto STATIC ${EVO_PROTO_SOURCES})
target_include_directories(evo_proto PUBLIC ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(evo_proto PUBLIC protobuf::libprotobuf)

idlc_generate(TARGET evo_envelope FILES envelope.idl)
