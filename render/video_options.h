// options of the offscreen video of a run: the scenario's `video:` section
// (scenarios/video_spec.h), which the renderer takes as it is.
#pragma once

#include "scenarios/video_spec.h"

namespace cablesim::render {

using VideoOptions = scenario::VideoSpec;
using scenario::CameraMode;
using scenario::camera_mode_from_string;
using scenario::to_string;

}  // namespace cablesim::render
