# campaign: many runs of a scenario with sampled parameters in worker
# processes (results, aggregate, shards), falsification with NLopt, and the
# calibration of back-offs.
add_library(cablesim_campaign json_value.cc spec.cc results.cc executor.cc search.cc falsify.cc slurm.cc calibrate.cc)
target_include_directories(cablesim_campaign PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_campaign PUBLIC cablesim_scenarios cablesim_sim PRIVATE NLopt::nlopt)
