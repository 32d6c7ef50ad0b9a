# The wire: protobuf messages and the one DDS envelope type.
# protoc runs from the source root so that every file is known as "proto/x.proto", the name
# the imports use; generated headers are included as "proto/x.pb.h".
# Paths from the source root: the wire's own files, the custom options that document typed
# parameters, and each problem's parameter messages (beside the problems, in sim/problems/params).
set(EVO_PROTOS proto/options proto/evo proto/algorithms proto/checkpoint proto/summary
    sim/problems/params/bench sim/problems/params/uf sim/problems/params/robot
    sim/problems/params/gait sim/problems/params/cpg sim/problems/params/lgp)
set(EVO_PROTOS ${EVO_PROTOS} PARENT_SCOPE)  # cmake/install.cmake installs the same files
set(EVO_PROTO_SOURCES)
foreach(name ${EVO_PROTOS})
  set(out ${CMAKE_BINARY_DIR}/${name}.pb.cc ${CMAKE_BINARY_DIR}/${name}.pb.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND protobuf::protoc --cpp_out=${CMAKE_BINARY_DIR} -I ${CMAKE_SOURCE_DIR}
            ${CMAKE_SOURCE_DIR}/${name}.proto
    DEPENDS ${CMAKE_SOURCE_DIR}/${name}.proto protobuf::protoc
    COMMENT "protoc ${name}.proto"
    VERBATIM)
  list(APPEND EVO_PROTO_SOURCES ${out})
endforeach()
add_custom_target(evo_proto_generated DEPENDS ${EVO_PROTO_SOURCES})
add_library(evo_proto ${EVO_SDK_LIBRARY_TYPE} ${EVO_PROTO_SOURCES})
# In the build tree headers are found from the source and binary roots ("proto/evo.pb.h",
# "algorithms/problem.hpp", <evo/plugin.hpp>); installed, from include/evo and include.
target_include_directories(evo_proto PUBLIC
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}> $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/evo> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(evo_proto PUBLIC protobuf::libprotobuf)

idlc_generate(TARGET evo_envelope FILES envelope.idl)
evo_sdk_library(evo_proto)
