# vrm_bench: interpreted instructions/s of random Paper III programs, full vs effective
# (introns removed), and the speed-up from intron removal, measured in one run.
add_executable(vrm_bench vrm_bench.cpp)
target_link_libraries(vrm_bench PRIVATE evo_algorithms)
evo_warnings(vrm_bench)
