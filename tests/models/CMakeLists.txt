cablesim_test(test_rope SOURCES test_rope.cc LIBS cablesim_sim)
