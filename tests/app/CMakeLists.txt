# the command line: exit status and messages
cablesim_cli_test(app_check_valid EXIT 0
  COMMAND "$<TARGET_FILE:cablesim> check ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml" REGEX "valid")

# a bad scenario: exit status 3 and a message naming file, line, column and key
cablesim_cli_test(app_check_unknown_key EXIT 3
  COMMAND "$<TARGET_FILE:cablesim> check ${CMAKE_CURRENT_SOURCE_DIR}/bad_unknown_key.yaml"
  REGEX "bad_unknown_key.yaml:4:23: cable.lenght: unknown key")

cablesim_cli_test(app_run_missing_file EXIT 3
  COMMAND "$<TARGET_FILE:cablesim> run no_such_file.yaml"
  REGEX "no_such_file.yaml.*cannot open file")

cablesim_cli_test(app_bad_set EXIT 3
  COMMAND "$<TARGET_FILE:cablesim> check ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --set load.mass=-2"
  REGEX "--set load.mass=-2.*load.mass: value -2 out of range")

# a run that ends ok although its NMPC never succeeded says so
cablesim_cli_test(app_run_reports_nmpc_failures EXIT 0
  COMMAND "$<TARGET_FILE:cablesim> run ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --set duration=0.2 --set nmpc.solver.qp_max_iterations=1 --no-video --out ${CMAKE_CURRENT_BINARY_DIR}/nmpc_failures"
  REGEX "paper_4uav: ok.*memory: [0-9]+ of [0-9]+ MB in 2 MiB pages \\((done|partial|advised_only|unsupported)\\).*the NMPC did not succeed in 21 of 21 solves")

# --small-pages leaves the run's memory in the kernel's default pages
cablesim_cli_test(app_run_small_pages EXIT 0
  COMMAND "$<TARGET_FILE:cablesim> run ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --set duration=0.05 --no-video --small-pages --out ${CMAKE_CURRENT_BINARY_DIR}/small_pages"
  REGEX "paper_4uav: ok.*paper_4uav: memory in the kernel's default pages")

# every subcommand prints its usage and options with --help and -h, on stdout, and exits 0
foreach(cmd run check render plot campaign falsify report)
  cablesim_cli_test(app_help_${cmd} EXIT 0
    COMMAND "($<TARGET_FILE:cablesim> ${cmd} --help 2>/dev/null)"
    REGEX "^usage: cablesim ${cmd} .*  --[a-z]")
  cablesim_cli_test(app_help_short_${cmd} EXIT 0
    COMMAND "($<TARGET_FILE:cablesim> ${cmd} -h 2>/dev/null)"
    REGEX "^usage: cablesim ${cmd} ")
endforeach()
# --help wins over the other arguments (nothing is run)
cablesim_cli_test(app_help_with_file EXIT 0
  COMMAND "$<TARGET_FILE:cablesim> run no_such_file.yaml --help"
  REGEX "^usage: cablesim run FILE.*--no-video")
# an unknown option is still bad usage
cablesim_cli_test(app_run_unknown_option EXIT 2
  COMMAND "$<TARGET_FILE:cablesim> run ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --no-such-option"
  REGEX "unexpected argument '--no-such-option'")

# --version: the project's version and MuJoCo's (library and headers)
cablesim_cli_test(app_version EXIT 0
  COMMAND "$<TARGET_FILE:cablesim> --version"
  REGEX "^cablesim ${PROJECT_VERSION}.MuJoCo 2\\.2\\.2 \\(library\\), built with the headers of 2\\.2\\.2")

# the summary.json lookups of tests/test_util.h
cablesim_test(test_summary_lookup SOURCES test_summary_lookup.cc LIBS cablesim_campaign)

# a trailing --set or --out without its value says what it needs
cablesim_cli_test(app_run_trailing_set EXIT 2
  COMMAND "$<TARGET_FILE:cablesim> run ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --set"
  REGEX "--set needs key.path=value")
cablesim_cli_test(app_run_trailing_out EXIT 2
  COMMAND "$<TARGET_FILE:cablesim> run ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --out"
  REGEX "--out needs a folder")

# a file size limit (SIGXFSZ ignored: writes past it fail) ends the run with io_error, exit status 1
cablesim_cli_test(app_run_io_error EXIT 1
  COMMAND "(ulimit -f 100 && trap '' XFSZ && $<TARGET_FILE:cablesim> run ${CABLESIM_ROOT}/scenarios/paper_4uav.yaml --no-video --set duration=2 --out ${CMAKE_CURRENT_BINARY_DIR}/io_error)"
  REGEX "paper_4uav: io_error \\(cannot write [a-z]+\\.csv: File too large")
