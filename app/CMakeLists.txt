# app: the cablesim command line tool.
add_executable(cablesim main.cc)
target_link_libraries(cablesim PRIVATE cablesim_sim cablesim_scenarios)
