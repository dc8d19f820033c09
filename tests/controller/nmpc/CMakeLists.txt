# finite-difference checks of every analytic derivative of the NMPC
cablesim_test(test_nmpc_derivatives SOURCES test_nmpc_derivatives.cc LIBS cablesim_nmpc)
