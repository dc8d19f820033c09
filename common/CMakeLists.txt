# common: the math every layer shares (SO(3) and quaternion helpers, small
# fixed-size Eigen types). depends on Eigen only.
add_library(cablesim_common so3.cc)
target_include_directories(cablesim_common PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_common PUBLIC Eigen3::Eigen)
