// frames per second of the video path, rendering and encoding together, on the paper's
// 4-UAV scenario with every overlay drawn (ghost, predicted paths, tension colours, text).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/mjcf.h"
#include "render/renderer.h"
#include "render/video_encoder.h"
#include "scenarios/scenario.h"

namespace {

using namespace cablesim;

constexpr int kFramesPerClip = 60;  // 2 s of video at 30 fps per iteration
constexpr int kNodes = 21;          // NMPC nodes drawn per path

struct World {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<double> q0;
  World() {
    const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
    const std::string xml = models::build_mjcf(s);
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    mj_makeEmptyFileVFS(&vfs, "model.xml", static_cast<int>(xml.size()));
    std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, "model.xml")], xml.data(), xml.size());
    char err[1000];
    m = mj_loadXML("model.xml", &vfs, err, sizeof(err));
    mj_deleteVFS(&vfs);
    if (!m) throw std::runtime_error(err);
    d = mj_makeData(m);
    q0.assign(m->qpos0, m->qpos0 + m->nq);
  }
  ~World() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  // frame j: the whole formation flies a slow arc (every free joint shifted alike)
  void pose(int j, render::Overlay& ov) {
    const double t = j / 30.0;
    const double dx = 3.0 * std::sin(0.3 * t), dy = 2.0 * (1 - std::cos(0.3 * t)), dz = 0.5 * t;
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = q0[i];
    for (int jn = 0; jn < m->njnt; ++jn)
      if (m->jnt_type[jn] == mjJNT_FREE) {
        const int a = m->jnt_qposadr[jn];
        d->qpos[a] += dx;
        d->qpos[a + 1] += dy;
        d->qpos[a + 2] += dz;
      }
    mj_kinematics(m, d);
    ov.time = t;
    ov.pos_err = 0.5;
    ov.att_err_deg = 10;
    ov.margin_min = 0.2;
    ov.cable_tension = {5.0 + 10 * t, 20, 30, 0.0};
    ov.has_reference = true;
    ov.ref_position = {10, 3, 5};
    ov.ref_quaternion = {0.27, -0.27, 0.65, 0.65};
    const int n = 4;
    ov.path_nodes = kNodes;
    ov.load_path.resize(3 * kNodes);
    ov.uav_path.resize(3 * kNodes * n);
    const int load = mj_name2id(m, mjOBJ_BODY, "load");
    for (int k = 0; k < kNodes; ++k)
      for (int c = 0; c < 3; ++c) {
        ov.load_path[3 * k + c] = d->xpos[3 * load + c] + 0.1 * k;
        for (int i = 0; i < n; ++i) {
          const int b = mj_name2id(m, mjOBJ_BODY, ("uav" + std::to_string(i)).c_str());
          ov.uav_path[3 * (kNodes * i + k) + c] = d->xpos[3 * b + c] + 0.1 * k;
        }
      }
  }
};

render::VideoOptions options(int w, int h) {
  render::VideoOptions o;
  o.width = w;
  o.height = h;
  return o;
}

// render + encode: one iteration is a 2 s clip, including the wait for ffmpeg to finish
void BM_RenderAndEncode(benchmark::State& state) {
  World w;
  render::Renderer r(w.m, options(state.range(0), state.range(1)), {0.05, 5, 45});
  render::Overlay ov;
  const std::string path = (std::filesystem::temp_directory_path() / "cablesim_bench_render.mp4").string();
  int status = 0;
  for (auto _ : state) {
    render::VideoEncoder enc(path, r.width(), r.height(), 30);
    for (int j = 0; j < kFramesPerClip; ++j) {
      w.pose(j, ov);
      enc.write(r.render(w.d, ov).data());
    }
    status |= enc.finish();
  }
  std::remove(path.c_str());
  if (status != 0) state.SkipWithError("ffmpeg failed");
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()) * kFramesPerClip,
                                             benchmark::Counter::kIsRate);
  state.SetLabel(r.gl_renderer());
}
BENCHMARK(BM_RenderAndEncode)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)
    ->UseRealTime()->MinTime(2.0);

// rendering alone (what the encoder's share is)
void BM_RenderOnly(benchmark::State& state) {
  World w;
  render::Renderer r(w.m, options(state.range(0), state.range(1)), {0.05, 5, 45});
  render::Overlay ov;
  int j = 0;
  for (auto _ : state) {
    w.pose(j++ % 600, ov);
    benchmark::DoNotOptimize(r.render(w.d, ov).data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderOnly)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
