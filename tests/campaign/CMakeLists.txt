# campaign: file format, sampling, records and aggregate; the search on toy
# functions; real campaigns and falsification through the cablesim binary.
cablesim_test(test_campaign_spec SOURCES test_spec.cc LIBS cablesim_campaign)
cablesim_test(test_campaign_search SOURCES test_search.cc LIBS cablesim_campaign)
cablesim_test(test_campaign_runs SOURCES test_runs.cc LIBS cablesim_campaign)
target_compile_definitions(test_campaign_runs PRIVATE CABLESIM_BINARY="$<TARGET_FILE:cablesim>")
add_dependencies(test_campaign_runs cablesim)
