
foreach(dir qp nmpc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# geometric inner loop and rotor allocation
cablesim_test(test_allocation SOURCES test_allocation.cc LIBS cablesim_controller)
cablesim_test(test_geometric SOURCES test_geometric.cc LIBS cablesim_controller)
# controller sources built again with Eigen's allocation check switched on
cablesim_test(test_geometric_nomalloc SOURCES test_geometric_nomalloc.cc
              ${CABLESIM_ROOT}/controller/geometric.cc ${CABLESIM_ROOT}/controller/allocation.cc
              ${CABLESIM_ROOT}/common/so3.cc LIBS Eigen3::Eigen)
target_compile_definitions(test_geometric_nomalloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
# eigen_assert carries the check: keep it in Release builds
target_compile_options(test_geometric_nomalloc PRIVATE -UNDEBUG)
# closed loop in MuJoCo: one UAV alone, four UAVs with the foundation load
cablesim_test(test_geometric_mujoco SOURCES test_geometric_mujoco.cc
              LIBS cablesim_controller cablesim_models cablesim_scenarios cablesim_mujoco LABELS mujoco)
# cooperative geometric controller of the load (pure math)
cablesim_test(test_cooperative SOURCES test_cooperative.cc LIBS cablesim_controller)
cablesim_test(test_cooperative_nomalloc SOURCES test_cooperative_nomalloc.cc
              ${CABLESIM_ROOT}/controller/cooperative.cc ${CABLESIM_ROOT}/controller/geometric.cc
              ${CABLESIM_ROOT}/controller/allocation.cc ${CABLESIM_ROOT}/common/so3.cc LIBS Eigen3::Eigen)
target_compile_definitions(test_cooperative_nomalloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(test_cooperative_nomalloc PRIVATE -UNDEBUG)
