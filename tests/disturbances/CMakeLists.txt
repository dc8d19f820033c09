# disturbances: scenario keys and rejections, physical effects, statistics,
# closed-loop and run-loop behaviour, determinism, no allocation in a step
cablesim_test(test_disturbance_scenarios SOURCES test_disturbance_scenarios.cc LIBS cablesim_sim)
cablesim_test(test_disturbances SOURCES test_aero.cc test_actuators.cc test_sensing.cc test_computation.cc
              LIBS cablesim_sim cablesim_disturbances)
cablesim_test(test_disturbed_runs SOURCES test_disturbed_runs.cc test_stress_scenarios.cc LIBS cablesim_sim)
cablesim_test(test_disturbances_nomalloc SOURCES test_disturbances_nomalloc.cc LIBS cablesim_sim)
