cablesim_test(test_so3 SOURCES test_so3.cc LIBS cablesim_common)
