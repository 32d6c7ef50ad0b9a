# Builds the pendulum plugin against an installed evo:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/evo/is/installed && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(pendulum_plugin LANGUAGES CXX)
find_package(evo CONFIG REQUIRED)
evo_add_problem_plugin(pendulum pendulum.cpp PROTOS pendulum.proto)
