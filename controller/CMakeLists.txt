# controller: rotation helpers, geometric inner loops, NMPC.
add_library(cablesim_controller so3.cc)
target_include_directories(cablesim_controller PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_controller PUBLIC Eigen3::Eigen)
