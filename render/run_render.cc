#include "render/run_render.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <vector>

#include <mujoco/mujoco.h>

#include "render/csv.h"
#include "scenarios/scenario.h"
#include "render/video_recorder.h"

namespace cablesim::render {

namespace {

RenderRunResult fail(RenderRunStatus s, const std::string& msg) {
  RenderRunResult r;
  r.status = s;
  r.message = msg;
  return r;
}

struct RunSettings {
  double duration = 0;  // s, 0 = unknown
  TensionScale tension;
};

// what the video needs of the run's scenario.yaml, read by the scenario loader
RunSettings read_scenario(const std::string& path) {
  RunSettings s;
  try {
    const scenario::Scenario sc = scenario::load_file(path);
    s.duration = sc.duration;
    // the safety limits of the truth colour the cables
    if (sc.limits.tension.enabled) {
      s.tension.t_min = sc.limits.tension.min;
      s.tension.t_max = sc.limits.tension.max;
    } else {
      std::fprintf(stderr, "render: %s has no limits.tension: taut cables are drawn green\n", path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render: cannot read %s (%s): duration from qpos.csv\n", path.c_str(), e.what());
  }
  return s;
}

// last time stamp of a CSV log (first column), NaN if none
double last_time(const std::string& path) {
  CsvReader csv(path);
  std::vector<double> row;
  double t = std::nan("");
  while (csv.next(row)) t = row[0];
  return t;
}

// prediction.csv in solves: consecutive rows with the same t form one prediction
class PredictionStream {
 public:
  explicit PredictionStream(const std::string& path) : csv_(path) {
    if (csv_.ok() && csv_.header()[0] == "t") have_ = csv_.next(row_);
  }
  const std::vector<std::string>& header() const {
    static const std::vector<std::string> none;
    return csv_.ok() ? csv_.header() : none;
  }
  // hands the recorder every solve with solve time <= t
  void feed_until(double t, VideoRecorder& rec) {
    while (have_ && row_[0] <= t) {
      const double ts = row_[0];
      rows_.clear();
      int nodes = 0;
      while (have_ && row_[0] == ts) {
        rows_.insert(rows_.end(), row_.begin(), row_.end());
        ++nodes;
        have_ = csv_.next(row_);
      }
      rec.set_prediction(rows_.data(), nodes);
    }
  }

 private:
  CsvReader csv_;
  std::vector<double> row_, rows_;
  bool have_ = false;
};

}  // namespace

RenderRunResult render_run(const std::string& run_dir, const VideoOptions& opt,
                           const std::string& output) {
  opt.validate();
  const std::string dir = run_dir.empty() ? "." : run_dir;
  const std::string out = output.empty() ? dir + "/video.mp4" : output;

  char err[1000] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> model(
      mj_loadXML((dir + "/model.xml").c_str(), nullptr, err, sizeof(err)), mj_deleteModel);
  if (!model) {
    std::FILE* f = std::fopen((dir + "/model.xml").c_str(), "r");
    if (!f) return fail(RenderRunStatus::missing_input, dir + "/model.xml cannot be read");
    std::fclose(f);
    return fail(RenderRunStatus::bad_input, "model.xml: " + std::string(err));
  }
  const mjModel* m = model.get();

  CsvReader qpos(dir + "/qpos.csv");
  if (!qpos.ok()) return fail(RenderRunStatus::missing_input, dir + "/qpos.csv cannot be read");
  if (static_cast<int>(qpos.header().size()) != m->nq + 1 || qpos.header()[0] != "t")
    return fail(RenderRunStatus::bad_input, "qpos.csv: expected columns t and " +
                                                std::to_string(m->nq) + " qpos values");
  CsvReader log(dir + "/log.csv");
  if (!log.ok()) std::fprintf(stderr, "render: no log.csv in %s: no annotations\n", dir.c_str());
  const int log_t = log.ok() ? log.column("t") : -1;
  PredictionStream pred(dir + "/prediction.csv");

  RunSettings run = read_scenario(dir + "/scenario.yaml");
  if (!(run.duration > 0)) run.duration = last_time(dir + "/qpos.csv");
  if (!(run.duration > 0)) return fail(RenderRunStatus::bad_input, "qpos.csv has no samples");

  RenderRunResult result;
  try {
    VideoRecorder rec(m, opt, run.tension, out, run.duration,
                      log.ok() ? log.header() : std::vector<std::string>{}, pred.header());
    result.gl_renderer = rec.renderer().gl_renderer();
    std::vector<double> q, row;
    bool warned = false;
    while (qpos.next(q)) {
      const double t = q[0];
      // log.csv has one row per qpos.csv row, in the same order
      const bool have_row = log.ok() && log.next(row);
      if (have_row && log_t >= 0 && std::fabs(row[log_t] - t) > 1e-9 && !warned) {
        std::fprintf(stderr, "render: log.csv and qpos.csv times differ at t = %g s\n", t);
        warned = true;
      }
      pred.feed_until(t, rec);
      if (rec.add_sample(t, q.data() + 1, have_row ? row.data() : nullptr) != EncodeStatus::ok)
        break;
    }
    if (!qpos.error().empty()) result.message = "qpos.csv: " + qpos.error();
    const int status = rec.finish();
    result.frames = rec.frames();
    if (status != 0) {
      result.status = RenderRunStatus::encoder_failed;
      result.message = "ffmpeg exited with status " + std::to_string(status);
    } else if (!result.message.empty()) {
      result.status = RenderRunStatus::bad_input;
    }
  } catch (const std::runtime_error& e) {
    return fail(RenderRunStatus::encoder_failed, e.what());
  }
  return result;
}

}  // namespace cablesim::render
