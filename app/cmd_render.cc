// cablesim render RUN_DIR: the video of a finished run, again, from its log;
// cablesim plot RUN_DIR...: the paper's figures of finished runs (or --bench: the
// bench_nmpc timing box plots).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "app/commands.h"
#include "render/plots.h"
#include "render/run_render.h"
#include "scenarios/scenario.h"

namespace cablesim::app {

namespace {

int to_int(const std::string& flag, const std::string& v) {
  try {
    size_t used = 0;
    const int x = std::stoi(v, &used);
    if (used == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(flag + ": expected an integer, got '" + v + "'");
}

}  // namespace

int render_video(const std::string& run_dir, const render::VideoOptions& opt, const std::string& output) {
  const auto r = render::render_run(run_dir, opt, output);
  if (r.status != render::RenderRunStatus::ok) {
    std::fprintf(stderr, "cablesim: video failed: %s\n", r.message.c_str());
    return 1;
  }
  std::fprintf(stderr, "video: %ld frames at %dx%d, %d fps (%s) -> %s\n", r.frames, opt.width, opt.height, opt.fps,
               r.gl_renderer.c_str(), output.empty() ? (run_dir + "/video.mp4").c_str() : output.c_str());
  return 0;
}

int cmd_render(const std::vector<std::string>& args) {
  // options with values; the run's own scenario gives the defaults
  std::string dir, out;
  std::vector<std::pair<std::string, std::string>> opts;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) == 0 && i + 1 < args.size()) {
      opts.emplace_back(a, args[++i]);
    } else if (a.rfind("--", 0) != 0 && dir.empty()) {
      dir = a;
    } else {
      std::fprintf(stderr, "cablesim: unexpected argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (dir.empty()) {
    std::fprintf(stderr, "cablesim: missing RUN_DIR\n");
    return 2;
  }
  const std::string yaml = dir + "/scenario.yaml";
  render::VideoOptions v = std::filesystem::exists(yaml) ? scenario::load_file(yaml).video : render::VideoOptions{};
  for (const auto& [k, val] : opts) {
    if (k == "--width") v.width = to_int(k, val);
    else if (k == "--height") v.height = to_int(k, val);
    else if (k == "--fps") v.fps = to_int(k, val);
    else if (k == "--camera") v.camera = render::camera_mode_from_string(val);
    else if (k == "--out") out = val;
    else {
      std::fprintf(stderr, "cablesim: unknown option '%s'\n", k.c_str());
      return 2;
    }
  }
  v.validate();
  return render_video(dir, v, out);
}

int cmd_plot(const std::vector<std::string>& args) {
  std::vector<std::string> dirs;
  std::string solve_time;
  if (!args.empty() && args[0] == "--bench") {
    if (args.size() != 3) {
      std::fprintf(stderr, "cablesim: usage: cablesim plot --bench BENCH.csv OUT.png\n");
      return 2;
    }
    const int rc = render::plot_bench(args[1], args[2]);
    if (rc != 0) std::fprintf(stderr, "cablesim: plotting failed (status %d)\n", rc);
    return rc == 0 ? 0 : 1;
  }
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--solve-time" && i + 1 < args.size()) {
      solve_time = args[++i];
    } else if (args[i].rfind("--", 0) == 0) {
      std::fprintf(stderr, "cablesim: unknown option '%s'\n", args[i].c_str());
      return 2;
    } else {
      dirs.push_back(args[i]);
    }
  }
  if (dirs.empty()) {
    std::fprintf(stderr, "cablesim: missing RUN_DIR\n");
    return 2;
  }
  const int rc = render::plot_runs(dirs, solve_time);
  if (rc != 0) std::fprintf(stderr, "cablesim: plotting failed (status %d)\n", rc);
  return rc == 0 ? 0 : 1;
}

}  // namespace cablesim::app
