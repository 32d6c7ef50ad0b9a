# evo_add_problem_plugin(NAME SOURCE...): builds the problem plugin libNAME.so from SOURCEs,
# against evo::sim (every public header of evo and its dependencies come with it). The
# plugin's entry point (EVO_PROBLEM_PLUGIN) records NAME; only the entry point is exported.
# Load it with `evo ... --plugin path/to/libNAME.so` or through EVO_PLUGIN_PATH.
function(evo_add_problem_plugin name)
  if(NOT ARGN)
    message(FATAL_ERROR "evo_add_problem_plugin(${name}): name at least one source file")
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE evo::sim)
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_compile_definitions(${name} PRIVATE EVO_PLUGIN_NAME="${name}")
  set_target_properties(${name} PROPERTIES CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
endfunction()
