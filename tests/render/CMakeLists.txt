cablesim_test(test_render SOURCES test_render.cc LIBS cablesim_render)
cablesim_test(test_run_video SOURCES test_run_video.cc LIBS cablesim_render)
cablesim_test(test_plots SOURCES test_plots.cc LIBS cablesim_render)
