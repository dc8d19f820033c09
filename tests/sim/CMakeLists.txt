cablesim_test(test_physics SOURCES test_physics.cc LIBS cablesim_sim)
cablesim_test(test_runner SOURCES test_runner.cc LIBS cablesim_sim)
cablesim_test(test_model_vs_mujoco SOURCES test_model_vs_mujoco.cc LIBS cablesim_sim cablesim_nmpc)
