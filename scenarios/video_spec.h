// the scenario's `video:` section: the offscreen video of a run.
#pragma once

#include <array>
#include <string>

namespace cablesim::scenario {

// which view the video shows.
//   follow: tracks the formation (load and every UAV stay in view), fixed direction
//   fixed:  a given pose (fixed_position looking at fixed_lookat)
//   top:    straight down onto the formation, image up = world +y
//   side:   horizontal, along world +y, image right = world +x
enum class CameraMode { follow, fixed, top, side };

// "follow" | "fixed" | "top" | "side"; throws std::invalid_argument otherwise
CameraMode camera_mode_from_string(const std::string& s);
const char* to_string(CameraMode c);

struct VideoSpec {
  bool enabled = true;
  int width = 1280;                    // pixels, even (H.264 4:2:0)
  int height = 720;                    // pixels, even
  int fps = 30;                        // frames per second of video time (= simulated time)
  CameraMode camera = CameraMode::follow;
  double azimuth = -135.0;             // deg, follow camera heading (0 = looking along world +x)
  double elevation = -25.0;            // deg, follow camera pitch (negative = looking down)
  std::array<double, 3> fixed_position{-10.0, -10.0, 8.0};  // m, world, fixed camera eye
  std::array<double, 3> fixed_lookat{0.0, 0.0, 1.0};        // m, world, fixed camera target
  int samples = 0;                     // multisample anti-aliasing samples (0 = off; 4 costs ~3x)
  bool shadows = false;                // shadow of the light(s); roughly halves the frame rate
  int crf = 23;                        // x264 constant rate factor, 0 (lossless) .. 51
  std::string preset = "veryfast";     // x264 preset (ultrafast .. veryslow)

  // throws std::invalid_argument naming the offending field
  void validate() const;
};

}  // namespace cablesim::scenario
