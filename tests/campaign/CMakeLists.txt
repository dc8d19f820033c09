# campaign: file format, sampling, records and aggregate; the search on toy
# functions; real campaigns and falsification through the cablesim binary.
cablesim_test(test_campaign_spec SOURCES test_spec.cc LIBS cablesim_campaign)
cablesim_test(test_campaign_search SOURCES test_search.cc LIBS cablesim_campaign)
cablesim_test(test_campaign_runs SOURCES test_runs.cc LIBS cablesim_campaign)
target_compile_definitions(test_campaign_runs PRIVATE CABLESIM_BINARY="$<TARGET_FILE:cablesim>")
add_dependencies(test_campaign_runs cablesim)

# the command line: a real SIGINT and a resume, shards merged, errors
add_test(NAME campaign_cli_interrupt_resume COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh $<TARGET_FILE:cablesim>
         ${CMAKE_CURRENT_SOURCE_DIR}/small.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_interrupt)
set_tests_properties(campaign_cli_interrupt_resume PROPERTIES PASS_REGULAR_EXPRESSION "resumed, same aggregate")

set(_small ${CMAKE_CURRENT_SOURCE_DIR}/small.yaml)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/cli_shards)
cablesim_cli_test(campaign_cli_shards_merge EXIT 0
  COMMAND "rm -rf ${_out} && $<TARGET_FILE:cablesim> campaign ${_small} --out ${_out}/1 --shard 1/2 2>/dev/null && \
   $<TARGET_FILE:cablesim> campaign ${_small} --out ${_out}/2 --shard 2/2 2>/dev/null && \
   $<TARGET_FILE:cablesim> campaign merge ${_small} --out ${_out}/all ${_out}/1 ${_out}/2"
  REGEX "8 of 8 runs merged")

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_campaign.yaml "scenario: ${CMAKE_CURRENT_SOURCE_DIR}/hover_base.yaml\nruns: 4\nparameters:\n  load.mass: {uniform: [1, 2], relativ: true}\n")
cablesim_cli_test(campaign_cli_bad_file EXIT 3
  COMMAND "$<TARGET_FILE:cablesim> campaign ${CMAKE_CURRENT_BINARY_DIR}/bad_campaign.yaml"
  REGEX "bad_campaign.yaml:4:32: parameters.load.mass.relativ: unknown key")
cablesim_cli_test(campaign_cli_bad_usage EXIT 2
  COMMAND "$<TARGET_FILE:cablesim> campaign ${_small} --shard 3/2"
  REGEX "--shard needs K/N")
cablesim_cli_test(campaign_cli_falsify_needs_uniform EXIT 3
  COMMAND "$<TARGET_FILE:cablesim> falsify ${_small} --out ${CMAKE_CURRENT_BINARY_DIR}/cli_falsify"
  REGEX "small.yaml:10:3: parameters.uav.mass: falsify searches uniform parameters with lo < hi only")

# cablesim calibrate: the loop on a 2 s stand-in through the cablesim binary
cablesim_test(test_calibrate SOURCES test_calibrate.cc LIBS cablesim_campaign LABELS integration)
target_compile_definitions(test_calibrate PRIVATE CABLESIM_BINARY="$<TARGET_FILE:cablesim>")
add_dependencies(test_calibrate cablesim)
cablesim_cli_test(calibrate_cli_bad_target EXIT 2
  COMMAND "$<TARGET_FILE:cablesim> calibrate ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_standin.yaml --target 1.5"
  REGEX "--target must be in")
cablesim_cli_test(calibrate_cli_both_forms EXIT 3
  COMMAND "$<TARGET_FILE:cablesim> calibrate ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_standin.yaml --set nmpc.constraints.tension=[7,40] --out ${CMAKE_CURRENT_BINARY_DIR}/cli_calibrate_both"
  REGEX "nmpc.constraints.tension: nmpc.backoff sets")
# a scenario that gives its bounds in nmpc.constraints: calibrate would back them off
cablesim_cli_test(calibrate_cli_bounds_given EXIT 3
  COMMAND "$<TARGET_FILE:cablesim> calibrate ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_hold_base.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/cli_calibrate_bounds"
  REGEX "nmpc_hold_base.yaml[^ ]*: nmpc.constraints.tension: nmpc.backoff sets")
