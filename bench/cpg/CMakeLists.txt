# oscillation_fraction: the pilot study's table (thesis §5.4.1): the fraction of 1 000
# random 5-unit networks per CPG model whose output oscillates (cpg.oscillation), plus the
# CPU cost of one evaluation.
add_executable(cpg_oscillation_fraction oscillation_fraction.cpp)
target_link_libraries(cpg_oscillation_fraction PRIVATE evo_sim)
evo_warnings(cpg_oscillation_fraction)

# cpg_biped14_bench: ODE steps/s of biped14, the CPG share of a control step and the CPU of
# one 40 s cpg.biped14 evaluation.
add_executable(cpg_biped14_bench biped14_bench.cpp)
target_link_libraries(cpg_biped14_bench PRIVATE evo_sim evo_coordinator)
evo_warnings(cpg_biped14_bench)
