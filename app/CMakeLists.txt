# app: the cablesim command line tool, one file per group of subcommands.
add_executable(cablesim main.cc commands.cc cmd_run.cc cmd_render.cc cmd_campaign.cc cmd_keys.cc cmd_report.cc cmd_cluster.cc cmd_calibrate.cc)
target_include_directories(cablesim PRIVATE ${CABLESIM_ROOT})
target_compile_definitions(cablesim PRIVATE CABLESIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(cablesim PRIVATE cablesim_sim cablesim_scenarios cablesim_render cablesim_campaign cablesim_mujoco)
