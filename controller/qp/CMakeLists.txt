# structure-exploiting OCP QP solver (interior point + Riccati) for the NMPC.
# one concern per source: data (dims, data, solution), options, workspace
# allocation, the stage operators, the generated product kernels, the data
# load, the declared structure, the iterate (start, residuals, update), the
# Riccati recursion, the interior-point iterations, the real-time step and
# the count of an iteration's flops.
set(CABLESIM_QP_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_data.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_options.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_workspace.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_stage.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_kernels.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_load.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_structure.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_iterate.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_riccati.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_ipm.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_rti.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp_flops.cc
    CACHE INTERNAL "qp solver sources (tests compile them with EIGEN_RUNTIME_NO_MALLOC)")
add_library(cablesim_qp ${CABLESIM_QP_SOURCES})
target_include_directories(cablesim_qp PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_qp PUBLIC Eigen3::Eigen PRIVATE cablesim_xsmm)
