cablesim_test(test_bridge SOURCES test_bridge.cc LIBS cablesim_bridge cablesim_sim)
