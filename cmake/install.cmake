# `cmake --install build --prefix P` installs the evo SDK: bin/evo, the shared libraries,
# the public headers under include/evo, the CMake package (lib/cmake/evo), the data files
# problems look up (share/evo/<paper>/: arenas, models, signals), the Python evaluator module
# (share/evo/python) and the example plugin's sources (share/evo/examples/plugins).
# Two components: `runtime` (bin/evo, the shared libraries, share/evo's data files and Python
# module: what running evo needs, the container image's contents; deploy/Dockerfile installs
# it with `--component runtime`) and `sdk` (headers, CMake package, example plugin sources:
# what building a plugin needs). Without --component both are installed.
include(CMakePackageConfigHelpers)

foreach(part proto algorithms sim)
  set_target_properties(evo_${part} PROPERTIES EXPORT_NAME ${part})
endforeach()
install(TARGETS evo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(TARGETS evo_proto evo_algorithms evo_sim EXPORT evoTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sdk)

set(EVO_INCLUDE_DEST ${CMAKE_INSTALL_INCLUDEDIR}/evo)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/algorithms ${CMAKE_SOURCE_DIR}/sim
        DESTINATION ${EVO_INCLUDE_DEST} COMPONENT sdk FILES_MATCHING PATTERN "*.hpp")
# The wire's messages: each .proto with its generated header, under the path protoc gave it
# (so a plugin's own .proto can import "proto/options.proto").
foreach(name ${EVO_PROTOS})
  get_filename_component(folder ${name} DIRECTORY)
  install(FILES ${CMAKE_BINARY_DIR}/${name}.pb.h ${CMAKE_SOURCE_DIR}/${name}.proto
          DESTINATION ${EVO_INCLUDE_DEST}/${folder} COMPONENT sdk)
endforeach()
install(FILES ${CMAKE_SOURCE_DIR}/include/evo/plugin.hpp ${CMAKE_BINARY_DIR}/include/evo/version.hpp
        DESTINATION ${EVO_INCLUDE_DEST} COMPONENT sdk)

set(EVO_CMAKE_DEST ${CMAKE_INSTALL_LIBDIR}/cmake/evo)
install(EXPORT evoTargets NAMESPACE evo:: DESTINATION ${EVO_CMAKE_DEST} COMPONENT sdk)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/evoConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/evoConfig.cmake
                              INSTALL_DESTINATION ${EVO_CMAKE_DEST}
                              PATH_VARS CMAKE_INSTALL_BINDIR EVO_INCLUDE_DEST)
# A plugin runs only in the evo it was built against (the loader checks): exact versions.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/evoConfigVersion.cmake
                                 COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/evoConfig.cmake
              ${CMAKE_BINARY_DIR}/cmake/evoConfigVersion.cmake
              ${CMAKE_SOURCE_DIR}/cmake/evoPlugin.cmake
        DESTINATION ${EVO_CMAKE_DEST} COMPONENT sdk)

# Each paper's data files keep their place under its examples folder (share/evo/cpg/models/
# biped14.model, ...), so the names job files give them resolve the same way in both trees.
foreach(paper uf lgp-bipeds cpg gaits)
  foreach(kind arenas models signals)
    if(IS_DIRECTORY ${CMAKE_SOURCE_DIR}/examples/${paper}/${kind})
      install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/${paper}/${kind}
              DESTINATION ${CMAKE_INSTALL_DATADIR}/evo/${paper} COMPONENT runtime)
    endif()
  endforeach()
endforeach()
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/plugins/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/evo/examples/plugins COMPONENT sdk
        REGEX "plugins/CMakeLists\\.txt$" EXCLUDE)
# The Python module of the external problem's evaluators (the problem puts this folder on its
# programs' PYTHONPATH, sim/problems/external.cpp).
install(FILES ${CMAKE_SOURCE_DIR}/python/evo_evaluator.py DESTINATION ${CMAKE_INSTALL_DATADIR}/evo/python
        COMPONENT runtime)
