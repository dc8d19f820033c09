cablesim_test(test_so3 SOURCES test_so3.cc LIBS cablesim_controller)

foreach(dir qp nmpc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
