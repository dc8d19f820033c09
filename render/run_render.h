// renders a finished run's video again from its folder, without simulating:
// model.xml, qpos.csv (state), log.csv (annotations), prediction.csv (NMPC paths, optional),
// scenario.yaml (duration; nmpc.constraints.tension: [min, max] N for the cable colours).
#pragma once

#include <string>

#include "render/video_options.h"

namespace cablesim::render {

enum class RenderRunStatus {
  ok = 0,
  missing_input,   // model.xml or qpos.csv absent or unreadable
  bad_input,       // model does not load, qpos width differs from nq, malformed rows
  encoder_failed,  // ffmpeg stopped or exited with an error
};

struct RenderRunResult {
  RenderRunStatus status = RenderRunStatus::ok;
  long frames = 0;           // frames written
  std::string message;       // what went wrong (empty when ok)
  std::string gl_renderer;   // GL_RENDERER used
};

// writes output (default: run_dir/video.mp4). opt.enabled is ignored (asking is enabling).
// throws std::invalid_argument for invalid options only.
RenderRunResult render_run(const std::string& run_dir, const VideoOptions& opt,
                           const std::string& output = "");

}  // namespace cablesim::render
