cablesim_test(test_scenario SOURCES test_scenario.cc LIBS cablesim_scenarios)
