# vrm_bench: interpreted instructions/s of random Paper III programs, full vs effective
# (introns removed), and the speed-up from intron removal, measured in one run.
add_executable(vrm_bench vrm_bench.cpp)
target_link_libraries(vrm_bench PRIVATE evo_algorithms)
evo_warnings(vrm_bench)

# lgp_biped_bench: CPU per lgp.biped26 evaluation, the controller's share of it, the step
# cost and the projected time of Paper III's 25 000 tournaments, measured in one run.
add_executable(lgp_biped_bench lgp_biped_bench.cpp)
target_link_libraries(lgp_biped_bench PRIVATE evo_sim)
evo_warnings(lgp_biped_bench)
