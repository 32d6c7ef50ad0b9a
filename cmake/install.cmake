# `cmake --install build --prefix P` installs the evo SDK: bin/evo, the shared libraries,
# the public headers under include/evo, the CMake package (lib/cmake/evo), the data files
# problems look up (share/evo/<paper>/: arenas, models, signals, genomes), the Python evaluator module
# (share/evo/python) and the example plugin's sources (share/evo/examples/plugins).
include(CMakePackageConfigHelpers)

foreach(part proto algorithms sim)
  set_target_properties(evo_${part} PROPERTIES EXPORT_NAME ${part})
endforeach()
install(TARGETS evo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS evo_proto evo_algorithms evo_sim EXPORT evoTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

set(EVO_INCLUDE_DEST ${CMAKE_INSTALL_INCLUDEDIR}/evo)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/algorithms ${CMAKE_SOURCE_DIR}/sim
        DESTINATION ${EVO_INCLUDE_DEST} FILES_MATCHING PATTERN "*.hpp")
# The wire's messages: each .proto with its generated header, under the path protoc gave it
# (so a plugin's own .proto can import "proto/options.proto").
foreach(name ${EVO_PROTOS})
  get_filename_component(folder ${name} DIRECTORY)
  install(FILES ${CMAKE_BINARY_DIR}/${name}.pb.h ${CMAKE_SOURCE_DIR}/${name}.proto
          DESTINATION ${EVO_INCLUDE_DEST}/${folder})
endforeach()
install(FILES ${CMAKE_SOURCE_DIR}/include/evo/plugin.hpp ${CMAKE_BINARY_DIR}/include/evo/version.hpp
        DESTINATION ${EVO_INCLUDE_DEST})

set(EVO_CMAKE_DEST ${CMAKE_INSTALL_LIBDIR}/cmake/evo)
install(EXPORT evoTargets NAMESPACE evo:: DESTINATION ${EVO_CMAKE_DEST})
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
        DESTINATION ${EVO_CMAKE_DEST})

# Each paper's data files keep their place under its examples folder (share/evo/cpg/models/
# biped14.model, ...), so the names job files give them resolve the same way in both trees.
foreach(paper uf lgp-bipeds cpg gaits)
  foreach(kind arenas models signals genomes)
    if(IS_DIRECTORY ${CMAKE_SOURCE_DIR}/examples/${paper}/${kind})
      install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/${paper}/${kind}
              DESTINATION ${CMAKE_INSTALL_DATADIR}/evo/${paper})
    endif()
  endforeach()
endforeach()
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/plugins/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/evo/examples/plugins
        REGEX "plugins/CMakeLists\\.txt$" EXCLUDE)
# The Python module of the external problem's evaluators (the problem puts this folder on its
# programs' PYTHONPATH, sim/problems/external.cpp).
install(FILES ${CMAKE_SOURCE_DIR}/python/evo_evaluator.py DESTINATION ${CMAKE_INSTALL_DATADIR}/evo/python)
