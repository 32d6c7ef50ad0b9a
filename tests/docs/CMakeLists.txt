# The manual (docs/): its code snippets are the example files the other tests run.
evo_test(docs_snippets_test snippets_test.cpp)
target_compile_definitions(docs_snippets_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

evo_test(docs_problems_test problems_page_test.cpp)
target_link_libraries(docs_problems_test PRIVATE evo_sim)
target_compile_definitions(docs_problems_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

evo_test(docs_manual_test manual_test.cpp)
target_compile_definitions(docs_manual_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# docs/job-reference.md is generated from proto/evo.proto's descriptors and comments: protoc
# writes them, with every import and their source info, as one FileDescriptorSet that the
# test loads at run time.
set(EVO_JOB_DESCRIPTORS ${CMAKE_CURRENT_BINARY_DIR}/job_descriptors.binpb)
set(EVO_JOB_DESCRIPTOR_SOURCES)
foreach(name ${EVO_PROTOS})
  list(APPEND EVO_JOB_DESCRIPTOR_SOURCES ${CMAKE_SOURCE_DIR}/${name}.proto)
endforeach()
add_custom_command(
  OUTPUT ${EVO_JOB_DESCRIPTORS}
  COMMAND protobuf::protoc --include_imports --include_source_info
          --descriptor_set_out=${EVO_JOB_DESCRIPTORS} -I ${CMAKE_SOURCE_DIR}
          ${CMAKE_SOURCE_DIR}/proto/evo.proto
  DEPENDS ${EVO_JOB_DESCRIPTOR_SOURCES} protobuf::protoc
  COMMENT "protoc proto/evo.proto descriptors with comments"
  VERBATIM)
evo_test(docs_job_reference_test job_reference_test.cpp ${EVO_JOB_DESCRIPTORS})
target_link_libraries(docs_job_reference_test PRIVATE protobuf::libprotobuf)
target_compile_definitions(docs_job_reference_test PRIVATE EVO_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           EVO_JOB_DESCRIPTORS="${EVO_JOB_DESCRIPTORS}")
