# the command line: exit status and messages
add_test(NAME app_check_valid COMMAND cablesim check ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml)
set_tests_properties(app_check_valid PROPERTIES PASS_REGULAR_EXPRESSION "valid")

add_test(NAME app_check_unknown_key COMMAND cablesim check ${CMAKE_CURRENT_SOURCE_DIR}/bad_unknown_key.yaml)
set_tests_properties(app_check_unknown_key PROPERTIES WILL_FAIL TRUE)
add_test(NAME app_check_unknown_key_message COMMAND sh -c
  "$<TARGET_FILE:cablesim> check ${CMAKE_CURRENT_SOURCE_DIR}/bad_unknown_key.yaml 2>&1; echo exit=$?")
set_tests_properties(app_check_unknown_key_message PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_unknown_key.yaml:4:23: cable.lenght: unknown key.*exit=3")

add_test(NAME app_run_missing_file COMMAND sh -c "$<TARGET_FILE:cablesim> run no_such_file.yaml 2>&1; echo exit=$?")
set_tests_properties(app_run_missing_file PROPERTIES PASS_REGULAR_EXPRESSION "no_such_file.yaml.*cannot open file.*exit=3")

add_test(NAME app_bad_set COMMAND sh -c
  "$<TARGET_FILE:cablesim> check ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --set load.mass=-2 2>&1; echo exit=$?")
set_tests_properties(app_bad_set PROPERTIES PASS_REGULAR_EXPRESSION "--set load.mass=-2.*load.mass: value -2 out of range.*exit=3")

# a run that ends ok although its NMPC never succeeded says so
add_test(NAME app_run_reports_nmpc_failures COMMAND sh -c
  "$<TARGET_FILE:cablesim> run ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --set duration=0.2 --set nmpc.solver.qp_max_iterations=1 --no-video --out ${CMAKE_CURRENT_BINARY_DIR}/nmpc_failures 2>&1; echo exit=$?")
set_tests_properties(app_run_reports_nmpc_failures PROPERTIES
  PASS_REGULAR_EXPRESSION "paper_4uav: ok.*the NMPC did not succeed in 21 of 21 solves.*exit=0")
