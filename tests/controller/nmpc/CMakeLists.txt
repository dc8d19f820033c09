# finite-difference checks of every analytic derivative of the NMPC
cablesim_test(test_nmpc_derivatives SOURCES test_nmpc_derivatives.cc LIBS cablesim_nmpc)
# SQP / RTI on the paper's 4-UAV problem, status codes and fallbacks
cablesim_test(test_nmpc_solver SOURCES test_nmpc_solver.cc LIBS cablesim_nmpc)
