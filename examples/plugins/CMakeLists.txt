# The example plugins, built in the evo tree too (for the tests); each folder's own
# CMakeLists.txt builds it out of tree against an installed evo (docs/plugins.md).
include(${CMAKE_SOURCE_DIR}/cmake/evoPlugin.cmake)
evo_add_problem_plugin(rosenbrock rosenbrock/rosenbrock.cpp)
evo_add_problem_plugin(pendulum pendulum/pendulum.cpp)
