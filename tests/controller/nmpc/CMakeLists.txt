# finite-difference checks of every analytic derivative of the NMPC
cablesim_test(test_nmpc_derivatives SOURCES test_nmpc_derivatives.cc LIBS cablesim_nmpc)
# SQP / RTI on the paper's 4-UAV problem, status codes and fallbacks
cablesim_test(test_nmpc_solver SOURCES test_nmpc_solver.cc LIBS cablesim_nmpc cablesim_nmpc_test_access)
# the typed measured state against the ambient layout
cablesim_test(test_nmpc_measured_state SOURCES test_nmpc_measured_state.cc LIBS cablesim_nmpc)
# control steps without heap allocation: the nmpc, qp and so3 sources are compiled
# in with EIGEN_RUNTIME_NO_MALLOC and without NDEBUG (Eigen's check armed)
cablesim_test(test_nmpc_nomalloc SOURCES test_nmpc_nomalloc.cc ${CABLESIM_NMPC_SOURCES}
              ${CABLESIM_QP_SOURCES} ${CABLESIM_ROOT}/common/so3.cc LIBS Eigen3::Eigen cablesim_xsmm)
target_compile_definitions(test_nmpc_nomalloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(test_nmpc_nomalloc PRIVATE -UNDEBUG)
# the reference consistent with the model's dynamics along a trajectory
cablesim_test(test_consistent_reference SOURCES test_consistent_reference.cc LIBS cablesim_nmpc)
# constraints.tension_rate: the step of a plan's first tension, bounded
cablesim_test(test_nmpc_tension_rate SOURCES test_nmpc_tension_rate.cc LIBS cablesim_nmpc)
# the step budget: every step within it, stopped restarts continued
cablesim_test(test_nmpc_budget SOURCES test_nmpc_budget.cc LIBS cablesim_nmpc)
# the UAV references between nodes, per ReferenceInput
cablesim_test(test_uav_reference SOURCES test_uav_reference.cc LIBS cablesim_nmpc)
