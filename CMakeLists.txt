cmake_minimum_required(VERSION 3.22)
project(evo VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(EVO_WERROR "Treat warnings as errors" ON)
# Fuzzing build (scripts/fuzz.sh): clang only; every target gets coverage instrumentation and
# ASan + UBSan, and only the libraries and tests/fuzz are built.
option(EVO_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(EVO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EVO_FUZZ needs clang: CC=clang CXX=clang++ cmake -DEVO_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
set(EVO_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
if(EVO_WERROR)
  list(APPEND EVO_WARNINGS -Werror)
endif()

find_package(CycloneDDS REQUIRED)
find_package(Protobuf REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Threads REQUIRED)
include(GNUInstallDirs)

# The SDK libraries (evo_proto, evo_algorithms, evo_sim) are shared, so that problem plugins
# (docs/plugins.md) and the evo executable share one copy of the protobuf descriptors and of
# every registry; the fuzzing build links them statically. -fno-semantic-interposition keeps
# calls inside each library as direct (and inlinable) as in a static build.
if(EVO_FUZZ)
  set(EVO_SDK_LIBRARY_TYPE STATIC)
else()
  set(EVO_SDK_LIBRARY_TYPE SHARED)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# evo_sdk_library(target): the common settings of a library of the SDK.
function(evo_sdk_library target)
  if(EVO_SDK_LIBRARY_TYPE STREQUAL "SHARED")
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
endfunction()
# The plugin ABI: raised whenever a public header changes in a way that breaks plugins built
# before; a plugin must match both it and the evo version (sim/plugins.hpp).
set(EVO_PLUGIN_ABI 1)
configure_file(${CMAKE_SOURCE_DIR}/include/evo/version.hpp.in
               ${CMAKE_BINARY_DIR}/include/evo/version.hpp @ONLY)

# Project code gets the warnings; generated code (protobuf, idlc) does not.
function(evo_warnings target)
  target_compile_options(${target} PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:${EVO_WARNINGS}>")
endfunction()

enable_testing()

add_subdirectory(proto)
add_subdirectory(algorithms)
add_subdirectory(transport)
add_subdirectory(sim)
add_subdirectory(coordinator)
add_subdirectory(worker)
if(EVO_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(cli)
  add_subdirectory(bench)
  add_subdirectory(tests)
  add_subdirectory(examples/plugins)
  include(cmake/install.cmake)
endif()

