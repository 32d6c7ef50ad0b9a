# Tests of coordinator/: job files, and (added by their authors) dispatch, leases, checkpoints.
evo_test(job_file_test job_file_test.cpp)
target_link_libraries(job_file_test PRIVATE evo_jobfile evo_sim)
