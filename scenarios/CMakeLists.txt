# scenarios: the YAML scenario format (strict loader, validation) and the shipped scenario files.
add_library(cablesim_scenarios scenario.cc yaml_reader.cc)
target_include_directories(cablesim_scenarios PUBLIC ${CABLESIM_ROOT})
# the params structs of the controllers and the renderer validate themselves
target_link_libraries(cablesim_scenarios PUBLIC yaml-cpp cablesim_controller cablesim_nmpc cablesim_render)
