# gait_bench: gait.kondo17's cost: ODE steps/s and evaluations/s per core (dWorldStep against
# QuickStep), and the projected wall time of Paper VII's 900-evaluation experiment.
add_executable(gait_bench gait_bench.cpp)
target_link_libraries(gait_bench PRIVATE evo_sim)
evo_warnings(gait_bench)
