# bridge: MuJoCo state to the controllers' measurements, and truth metrics.
add_library(cablesim_bridge bridge.cc metrics.cc)
target_include_directories(cablesim_bridge PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_bridge PUBLIC cablesim_controller cablesim_models cablesim_mujoco Eigen3::Eigen)
