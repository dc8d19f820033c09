# centralized load-cable NMPC (multiple shooting, RK4, Gauss-Newton SQP / RTI).
set(CABLESIM_NMPC_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/params.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/model.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/constraints.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/cost.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/uav_reference.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/measured_state.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/nmpc.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_state.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_linearize.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_iterate.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_rti.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_modes.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/paper_problem.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/consistent_reference.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/step_cost.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_budget.cc
    CACHE INTERNAL "nmpc sources (tests compile them with EIGEN_RUNTIME_NO_MALLOC)")
add_library(cablesim_nmpc ${CABLESIM_NMPC_SOURCES})
target_include_directories(cablesim_nmpc PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_nmpc PUBLIC cablesim_common cablesim_qp Eigen3::Eigen)
# diagnostics of the NMPC for tests (test_access.h)
add_library(cablesim_nmpc_test_access test_access.cc)
target_link_libraries(cablesim_nmpc_test_access PUBLIC cablesim_nmpc)
