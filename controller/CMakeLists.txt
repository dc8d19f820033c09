# controller: geometric inner loops and rotor allocation (namespace controller);
# the NMPC and its QP solver are the sub-libraries below.
add_library(cablesim_controller geometric.cc allocation.cc cooperative.cc)
target_include_directories(cablesim_controller PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_controller PUBLIC cablesim_common Eigen3::Eigen)

# sub-libraries, each with its own CMakeLists: qp (structured QP solver), nmpc.
foreach(dir qp nmpc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
