# google benchmark executables (speed is measured here, never asserted in tests).
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED)
endif()

add_executable(bench_qp bench_qp.cc)
target_link_libraries(bench_qp PRIVATE cablesim_qp benchmark::benchmark)
