# structure-exploiting OCP QP solver (interior point + Riccati) for the NMPC.
set(CABLESIM_QP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ocp_qp.cc
    CACHE INTERNAL "qp solver sources (tests compile them with EIGEN_RUNTIME_NO_MALLOC)")
add_library(cablesim_qp ${CABLESIM_QP_SOURCES})
target_include_directories(cablesim_qp PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_qp PUBLIC Eigen3::Eigen)
