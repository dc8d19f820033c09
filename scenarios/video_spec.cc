#include "scenarios/video_spec.h"

#include "scenarios/keys.h"

#include <cmath>
#include <stdexcept>

namespace cablesim::scenario {

CameraMode camera_mode_from_string(const std::string& s) {
  CameraMode c = CameraMode::follow;
  if (!kCameraModes.parse(s, c)) {
    throw std::invalid_argument("video.camera: '" + s + "' is not one of follow, fixed, top, side");
  }
  return c;
}

const char* to_string(CameraMode c) { return kCameraModes(c); }

void VideoSpec::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("video." + what); };
  // H.264 with 4:2:0 chroma needs even sizes; 16 px is the smallest useful frame.
  if (width < 16 || width > 7680 || width % 2 != 0)
    fail("width: " + std::to_string(width) + " must be even and in [16, 7680]");
  if (height < 16 || height > 4320 || height % 2 != 0)
    fail("height: " + std::to_string(height) + " must be even and in [16, 4320]");
  if (fps < 1 || fps > 240) fail("fps: " + std::to_string(fps) + " must be in [1, 240]");
  if (!std::isfinite(azimuth)) fail("azimuth must be finite");
  if (!(elevation >= -90.0 && elevation <= 90.0)) fail("elevation must be in [-90, 90] deg");
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(fixed_position[k]) || !std::isfinite(fixed_lookat[k]))
      fail("fixed_position and fixed_lookat must be finite");
  if (camera == CameraMode::fixed) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k)
      d2 += (fixed_lookat[k] - fixed_position[k]) * (fixed_lookat[k] - fixed_position[k]);
    if (d2 < 1e-6) fail("fixed_lookat must differ from fixed_position");
  }
  if (samples < 0 || samples > 16) fail("samples: must be in [0, 16]");
  if (crf < 0 || crf > 51) fail("crf: must be in [0, 51]");
  static const char* presets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                  "medium",    "slow",      "slower",   "veryslow"};
  bool known = false;
  for (const char* p : presets) known = known || preset == p;
  if (!known) fail("preset: '" + preset + "' is not an x264 preset");
}

}  // namespace cablesim::scenario
