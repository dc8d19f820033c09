# the solver sources are compiled into the test with EIGEN_RUNTIME_NO_MALLOC and
# without NDEBUG, so Eigen's allocation check is armed. one file per concern of
# the solver: solve() against references, the structure, the real-time step,
# the flop count.
cablesim_test(test_qp SOURCES test_ocp_qp_solve.cc test_ocp_qp_structure.cc test_ocp_qp_rti.cc test_ocp_qp_flops.cc
              ocp_qp_test_util.cc ${CABLESIM_QP_SOURCES} LIBS Eigen3::Eigen cablesim_xsmm)
target_compile_definitions(test_qp PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(test_qp PRIVATE -UNDEBUG)
