# The example plugins, built in the evo tree too (for the tests); each folder's own
# CMakeLists.txt builds it out of tree against an installed evo (docs/plugins.md).
set(EVO_PROTO_IMPORT_DIR ${CMAKE_SOURCE_DIR})
include(${CMAKE_SOURCE_DIR}/cmake/evoPlugin.cmake)
evo_add_problem_plugin(rosenbrock rosenbrock/rosenbrock.cpp PROTOS rosenbrock/rosenbrock.proto)
evo_add_problem_plugin(pendulum pendulum/pendulum.cpp PROTOS pendulum/pendulum.proto)
