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
endif()

# The Python module of the external problem's evaluators (share/evo/python; the problem puts
# this folder on its programs' PYTHONPATH, sim/problems/external.cpp).
install(FILES python/evo_evaluator.py DESTINATION share/evo/python)
