# render: offscreen video (OSMesa + MuJoCo renderer + ffmpeg) and the paper's plots.
add_library(cablesim_render
  csv.cc
  plots.cc
  renderer.cc
  run_render.cc
  video_encoder.cc
  video_recorder.cc)
target_include_directories(cablesim_render PUBLIC ${CABLESIM_ROOT})
target_link_libraries(cablesim_render PUBLIC cablesim_scenarios cablesim_mujoco PRIVATE PkgConfig::OSMESA)
# plot_run() runs this interpreter on this script
target_compile_definitions(cablesim_render PRIVATE
  CABLESIM_PYTHON_EXE="${CABLESIM_PYTHON}"
  CABLESIM_PLOTS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plots.py")
