// videos of runs: a short simulated run recorded while it runs, then rendered again from
// its run folder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "render/run_render.h"
#include "render/video_recorder.h"
#include "tests/render/test_model.h"
#include "tests/render/video_probe.h"

namespace cablesim::render {
namespace {

namespace fs = std::filesystem;

constexpr int kUavs = 3;
constexpr double kDuration = 1.0;   // s
constexpr int kLogEvery = 5;        // physics steps of 2 ms: 100 Hz log
constexpr int kPredictEvery = 10;   // log samples: a 10 Hz "NMPC"
constexpr int kNodes = 11;

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

void write_row(std::FILE* f, const std::vector<double>& row) {
  for (std::size_t i = 0; i < row.size(); ++i) std::fprintf(f, i ? ",%.17g" : "%.17g", row[i]);
  std::fprintf(f, "\n");
}

// simulates a hovering formation for kDuration and writes a run folder in the documented
// format; with `rec`, also records the video while simulating (as the runner does)
struct ShortRun {
  fs::path dir;
  std::string xml = test::test_mjcf(kUavs);
  std::unique_ptr<mjModel, void (*)(mjModel*)> m{test::load_model(xml), mj_deleteModel};
  std::vector<std::string> log_cols, pred_cols;
  TensionScale tension{0.05, 5.0, 45.0};

  explicit ShortRun(const std::string& name) : dir(fs::path(testing::TempDir()) / name) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "model.xml") << xml;
    std::ofstream(dir / "scenario.yaml")
        << "name: short\nduration: " << kDuration << "\nuavs: {ring: {count: " << kUavs
        << ", radius: 0.5, height: 0.1}}\nlog:\n  rate: 100\n"
        << "limits: {tension: [5, 45], thrust: [0, 48], s_z_max: false}\n";
    log_cols = {"t", "load_px", "load_py", "load_pz"};
    for (int i = 0; i < kUavs; ++i) {
      log_cols.push_back("cable" + std::to_string(i) + "_length");
      log_cols.push_back("cable" + std::to_string(i) + "_tension");
    }
    for (int a = 0; a < m->nu; ++a) log_cols.push_back(mj_id2name(m.get(), mjOBJ_ACTUATOR, a));
    for (const char* c : {"ref_px", "ref_py", "ref_pz", "ref_qw", "ref_qx", "ref_qy", "ref_qz",
                          "pos_err", "att_err_deg", "margin_min"})
      log_cols.push_back(c);
    pred_cols = {"t", "k", "load_px", "load_py", "load_pz"};
    for (int i = 0; i < kUavs; ++i)
      for (const char* c : {"_px", "_py", "_pz"}) pred_cols.push_back("uav" + std::to_string(i) + c);
  }

  void simulate(VideoRecorder* rec) {
    mjData* d = mj_makeData(m.get());
    std::FILE* fq = std::fopen((dir / "qpos.csv").c_str(), "w");
    std::FILE* fl = std::fopen((dir / "log.csv").c_str(), "w");
    std::FILE* fp = std::fopen((dir / "prediction.csv").c_str(), "w");
    std::fprintf(fq, "t");
    for (int i = 0; i < m->nq; ++i) std::fprintf(fq, ",qpos%d", i);
    std::fprintf(fq, "\n");
    std::fprintf(fl, "%s\n", join(log_cols).c_str());
    std::fprintf(fp, "%s\n", join(pred_cols).c_str());
    // hover thrust per rotor: UAV (1 kg) and a third of the load (4 kg) each
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = (1.0 + 4.0 / kUavs) * 9.81 / 4 * (1 + 0.01 * a);
    const int load = mj_name2id(m.get(), mjOBJ_BODY, "load");
    const int steps = static_cast<int>(std::lround(kDuration / m->opt.timestep));
    std::vector<double> row(log_cols.size()), q(m->nq + 1), pred;
    for (int step = 0, sample = 0; step <= steps; ++step) {
      if (step % kLogEvery == 0) {
        mj_forward(m.get(), d);
        // log row
        std::size_t c = 0;
        row[c++] = d->time;
        for (int k = 0; k < 3; ++k) row[c++] = d->xipos[3 * load + k];
        double tmin = 1e9;
        for (int i = 0; i < kUavs; ++i) {
          double t = 0;
          for (int e = 0; e < d->nefc; ++e)
            if (d->efc_type[e] == mjCNSTR_LIMIT_TENDON && d->efc_id[e] == i) t += d->efc_force[e];
          row[c++] = d->ten_length[i];
          row[c++] = t;
          tmin = std::min(tmin, t);
        }
        for (int a = 0; a < m->nu; ++a) row[c++] = d->ctrl[a];
        const double ref[7] = {0.5, 0.3, 1.5, 0.966, 0.0, 0.0, 0.259};
        for (double r : ref) row[c++] = r;
        double err[3];
        for (int k = 0; k < 3; ++k) err[k] = d->xipos[3 * load + k] - ref[k];
        row[c++] = mju_norm3(err);
        row[c++] = 30.0 - 5.0 * d->time;
        row[c++] = tmin - tension.t_min;
        // prediction of a 10 Hz planner: straight lines from the current positions
        if (sample % kPredictEvery == 0) {
          pred.clear();
          for (int k = 0; k < kNodes; ++k) {
            std::vector<double> r = {d->time, static_cast<double>(k)};
            for (int b = 0; b <= kUavs; ++b) {
              const double* p = b == 0 ? d->xipos + 3 * load
                                       : d->xpos + 3 * mj_name2id(m.get(), mjOBJ_BODY,
                                                                  ("uav" + std::to_string(b - 1)).c_str());
              for (int j = 0; j < 3; ++j) r.push_back(p[j] + 0.05 * k * (j == 0 ? 1 : 0.5));
            }
            write_row(fp, r);
            pred.insert(pred.end(), r.begin(), r.end());
          }
          if (rec) rec->set_prediction(pred.data(), kNodes);
        }
        write_row(fl, row);
        q[0] = d->time;
        for (int i = 0; i < m->nq; ++i) q[i + 1] = d->qpos[i];
        write_row(fq, q);
        if (rec) rec->add_sample(d->time, d->qpos, row.data());
        ++sample;
      }
      if (step < steps) mj_step(m.get(), d);
    }
    std::fclose(fq);
    std::fclose(fl);
    std::fclose(fp);
    mj_deleteData(d);
  }
};

VideoOptions small() {
  VideoOptions o;
  o.width = 320;
  o.height = 240;
  o.fps = 30;
  return o;
}

TEST(RunVideo, ShortRunHasDurationTimesFpsFramesAndReRendersToTheSameFrames) {
  ShortRun run("short_run");
  const VideoOptions opt = small();
  std::vector<std::vector<std::uint8_t>> online;
  {
    VideoRecorder rec(run.m.get(), opt, run.tension, (run.dir / "video.mp4").string(),
                      kDuration, run.log_cols, run.pred_cols);
    rec.on_frame = [&](long, double, const std::vector<std::uint8_t>& rgb) { online.push_back(rgb); };
    run.simulate(&rec);
    EXPECT_EQ(rec.total_frames(), 30);
    EXPECT_EQ(rec.finish(), 0);
    EXPECT_EQ(rec.frames(), 30);
  }
  const test::VideoInfo info = test::probe((run.dir / "video.mp4").string());
  EXPECT_EQ(info.frames, std::lround(kDuration * opt.fps));
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);

  // the frames change along the run
  ASSERT_EQ(online.size(), 30u);
  EXPECT_NE(online.front(), online.back());

  // again from the folder alone
  const RenderRunResult r = render_run(run.dir.string(), opt, (run.dir / "again.mp4").string());
  ASSERT_EQ(r.status, RenderRunStatus::ok) << r.message;
  EXPECT_EQ(r.frames, 30);
  EXPECT_NE(r.gl_renderer.find("llvmpipe"), std::string::npos);
  const auto first = test::frame_hashes((run.dir / "video.mp4").string());
  const auto again = test::frame_hashes((run.dir / "again.mp4").string());
  ASSERT_EQ(first.size(), 30u);
  EXPECT_EQ(first, again);
}

TEST(RunVideo, ReRenderWithOtherCameraSizeAndRate) {
  ShortRun run("short_run_top");
  run.simulate(nullptr);
  VideoOptions opt = small();
  opt.camera = CameraMode::top;
  opt.width = 160;
  opt.height = 120;
  opt.fps = 10;
  const RenderRunResult r = render_run(run.dir.string(), opt);
  ASSERT_EQ(r.status, RenderRunStatus::ok) << r.message;
  const test::VideoInfo info = test::probe((run.dir / "video.mp4").string());
  EXPECT_EQ(info.frames, 10);
  EXPECT_EQ(info.width, 160);
  EXPECT_EQ(info.height, 120);
}

TEST(RunVideo, EachFrameShowsTheNearestSample) {
  // samples at 7 Hz (offset 1 ms: no exact ties), video at 10 fps
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(test::load_model(test::test_mjcf(2)),
                                                 mj_deleteModel);
  std::vector<double> qpos(m->qpos0, m->qpos0 + m->nq);
  VideoOptions opt = small();
  opt.width = 64;
  opt.height = 48;
  opt.fps = 10;
  std::vector<double> shown;
  VideoRecorder rec(m.get(), opt, {}, testing::TempDir() + "nearest.mp4", 2.0, {"t"});
  rec.on_frame = [&](long j, double t, const std::vector<std::uint8_t>&) {
    EXPECT_EQ(j, static_cast<long>(shown.size()));
    shown.push_back(t);
  };
  for (int k = 0; k < 14; ++k) {
    const double t = 0.001 + k / 7.0;
    rec.add_sample(t, qpos.data(), &t);
  }
  EXPECT_EQ(rec.finish(), 0);
  ASSERT_EQ(shown.size(), 20u);  // the last sample (1.858 s) covers frames up to 2 s
  for (int j = 0; j < 20; ++j) {
    const double tj = j / 10.0;
    int best = 0;
    for (int k = 1; k < 14; ++k)
      if (std::fabs(0.001 + k / 7.0 - tj) < std::fabs(0.001 + best / 7.0 - tj)) best = k;
    EXPECT_DOUBLE_EQ(shown[j], 0.001 + best / 7.0) << "frame " << j;
  }
}

TEST(RunVideo, MissingAndMalformedInputsAreReported) {
  const RenderRunResult none = render_run(testing::TempDir() + "no_such_run", small());
  EXPECT_EQ(none.status, RenderRunStatus::missing_input);
  EXPECT_FALSE(none.message.empty());

  ShortRun run("short_run_bad");
  run.simulate(nullptr);
  std::ofstream(run.dir / "qpos.csv") << "t,qpos0\n0,1\n";
  const RenderRunResult bad = render_run(run.dir.string(), small());
  EXPECT_EQ(bad.status, RenderRunStatus::bad_input);
}

TEST(RunVideo, RunWithoutAnnotationsStillRenders) {
  // an open-loop run: only qpos.csv and a log without closed-loop columns
  ShortRun run("short_run_plain");
  run.simulate(nullptr);
  fs::remove(run.dir / "prediction.csv");
  fs::remove(run.dir / "scenario.yaml");
  {
    std::ifstream in(run.dir / "log.csv");
    std::string header, line, out = "t\n";
    std::getline(in, header);
    while (std::getline(in, line)) out += line.substr(0, line.find(',')) + "\n";
    std::ofstream(run.dir / "log.csv") << out;
  }
  const RenderRunResult r = render_run(run.dir.string(), small());
  ASSERT_EQ(r.status, RenderRunStatus::ok) << r.message;
  // no scenario: the duration is the last logged time, 1 s
  EXPECT_EQ(test::probe((run.dir / "video.mp4").string()).frames, 30);
}

}  // namespace
}  // namespace cablesim::render
