# platform: the process's set-up for the control loop (huge pages).
add_library(cablesim_platform huge_pages.cc)
target_include_directories(cablesim_platform PUBLIC ${CABLESIM_ROOT})
