cablesim_test(test_render SOURCES test_render.cc LIBS cablesim_render)
