# google benchmark executables (speed is measured here, never asserted in tests).
if(NOT TARGET benchmark::benchmark)
  find_package(benchmark REQUIRED)
endif()

add_executable(bench_qp bench_qp.cc)
target_link_libraries(bench_qp PRIVATE cablesim_qp benchmark::benchmark)

add_executable(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE cablesim_render cablesim_models benchmark::benchmark)
target_include_directories(bench_render PRIVATE ${CABLESIM_ROOT})
target_compile_definitions(bench_render PRIVATE CABLESIM_SOURCE_DIR="${CABLESIM_ROOT}")

# NMPC real-time iteration, 2..10 UAVs (plain executable: medians and p99)
add_executable(bench_nmpc bench_nmpc.cc)
target_link_libraries(bench_nmpc PRIVATE cablesim_nmpc cablesim_platform)

# the consistent reference's cost per control step against the NMPC step (plain executable)
add_executable(bench_reference bench_reference.cc)
target_link_libraries(bench_reference PRIVATE cablesim_sim)
