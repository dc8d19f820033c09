# controller: rotation helpers, geometric inner loops, NMPC.
add_library(cablesim_controller so3.cc geometric.cc allocation.cc)
target_include_directories(cablesim_controller PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_controller PUBLIC Eigen3::Eigen)

# sub-libraries, each with its own CMakeLists: qp (structured QP solver), nmpc.
foreach(dir qp nmpc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
