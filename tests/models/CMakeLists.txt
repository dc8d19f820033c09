cablesim_test(test_rope SOURCES test_rope.cc LIBS cablesim_sim)
cablesim_test(test_mjcf SOURCES test_mjcf.cc LIBS cablesim_models)
