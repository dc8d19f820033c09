# campaigns on a real single-node Slurm started by the test itself (tools/slurm_local.sh)
add_test(NAME slurm_campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign.sh $<TARGET_FILE:cablesim>
         ${CMAKE_CURRENT_SOURCE_DIR}/cluster12.yaml ${CMAKE_CURRENT_BINARY_DIR}/slurm_campaign ${CABLESIM_ROOT}
         ${CABLESIM_PYTHON})
set_tests_properties(slurm_campaign PROPERTIES PASS_REGULAR_EXPRESSION "slurm campaign checked"
                     FAIL_REGULAR_EXPRESSION "FAIL: " LABELS slurm TIMEOUT 120 RUN_SERIAL TRUE)
