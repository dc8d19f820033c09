# models: MJCF generation from a scenario, compilation, and the index of named parts.
add_library(cablesim_models mjcf.cc index.cc)
target_include_directories(cablesim_models PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_models PUBLIC cablesim_scenarios cablesim_mujoco)
