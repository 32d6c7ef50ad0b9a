# The evo command.
file(GLOB EVO_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(evo ${EVO_CLI_SOURCES})
target_link_libraries(evo PRIVATE evo_coordinator evo_worker evo_sim)
evo_warnings(evo)
# `evo --version`: the version, the commit the build was configured at, the build type and
# the libraries' versions.
# -DEVO_GIT_COMMIT=... names it where there is no .git (deploy/Dockerfile's build context).
if(NOT EVO_GIT_COMMIT)
  execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD
                  OUTPUT_VARIABLE EVO_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(NOT EVO_GIT_COMMIT)
  set(EVO_GIT_COMMIT "unknown")
endif()
set(EVO_BUILD_TYPE_NAME "${CMAKE_BUILD_TYPE}")
if(NOT EVO_BUILD_TYPE_NAME)
  set(EVO_BUILD_TYPE_NAME "default")
endif()
target_compile_definitions(evo PRIVATE
  EVO_VERSION="${PROJECT_VERSION}" EVO_COMMIT="${EVO_GIT_COMMIT}" EVO_BUILD_TYPE="${EVO_BUILD_TYPE_NAME}"
  EVO_PROTOBUF_VERSION="${Protobuf_VERSION}" EVO_CYCLONEDDS_VERSION="${CycloneDDS_VERSION}"
  EVO_ODE_VERSION="${ODE_VERSION}")
