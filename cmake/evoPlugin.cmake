# evo_add_problem_plugin(NAME SOURCE... [PROTOS FILE.proto...]): builds the problem plugin
# libNAME.so from SOURCEs, against evo::sim (every public header of evo and its dependencies
# come with it). PROTOS are the plugin's parameter messages (docs/plugins.md): protoc compiles
# them into the plugin, with evo's own .proto files (proto/options.proto) on its import path;
# include their headers by file name ("NAME.pb.h"). The entry point (EVO_PROBLEM_PLUGIN)
# records NAME; only the entry point is exported. Load the plugin with
# `evo ... --plugin path/to/libNAME.so` or through EVO_PLUGIN_PATH.
function(evo_add_problem_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 EVO_PLUGIN "" "" "PROTOS")
  if(NOT EVO_PLUGIN_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "evo_add_problem_plugin(${name}): name at least one source file")
  endif()
  set(generated)
  foreach(proto ${EVO_PLUGIN_PROTOS})
    get_filename_component(proto_path ${proto} ABSOLUTE)
    get_filename_component(proto_dir ${proto_path} DIRECTORY)
    get_filename_component(proto_stem ${proto} NAME_WE)
    set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/${name}_protos)
    add_custom_command(
      OUTPUT ${out_dir}/${proto_stem}.pb.cc ${out_dir}/${proto_stem}.pb.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND protobuf::protoc --cpp_out=${out_dir} -I ${proto_dir} -I ${EVO_PROTO_IMPORT_DIR}
              ${proto_path}
      DEPENDS ${proto_path} protobuf::protoc
      COMMENT "protoc ${proto} (plugin ${name})"
      VERBATIM)
    list(APPEND generated ${out_dir}/${proto_stem}.pb.cc)
  endforeach()
  add_library(${name} MODULE ${EVO_PLUGIN_UNPARSED_ARGUMENTS} ${generated})
  if(generated)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/${name}_protos)
  endif()
  target_link_libraries(${name} PRIVATE evo::sim)
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_compile_definitions(${name} PRIVATE EVO_PLUGIN_NAME="${name}")
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
endfunction()
