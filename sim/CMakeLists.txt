# Problems (genome -> behaviour -> fitness) and the ODE worlds they simulate.
file(GLOB_RECURSE EVO_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(evo_sim ${EVO_SDK_LIBRARY_TYPE} ${EVO_SIM_SOURCES})
target_compile_definitions(evo_sim PUBLIC dDOUBLE)
# Last place problems look for data files such as examples/uf/arenas/*.arena (after
# $EVO_DATA_DIR and the folders next to the executable; sim/problems/detail/uf_problem.hpp).
target_compile_definitions(evo_sim PRIVATE EVO_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/examples")
# Where the external problem finds evo_evaluator.py last (after $EVO_PYTHON_DIR and
# <exe>/../share/evo/python; sim/problems/external.cpp).
target_compile_definitions(evo_sim PRIVATE EVO_SOURCE_PYTHON_DIR="${CMAKE_SOURCE_DIR}/python")
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(evo_sim PUBLIC evo_algorithms PkgConfig::ODE spdlog::spdlog)
target_link_libraries(evo_sim PRIVATE nlohmann_json::nlohmann_json)
evo_warnings(evo_sim)
evo_sdk_library(evo_sim)
target_link_libraries(evo_sim PRIVATE ${CMAKE_DL_LIBS})
# The name plugins link to, in the build tree as in an installed evo (cmake/evoPlugin.cmake).
add_library(evo::sim ALIAS evo_sim)
