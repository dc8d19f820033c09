// offscreen MuJoCo rendering of a cablesim model into RGB frames, without display or GPU:
// an OSMesa context on Mesa's llvmpipe rasterizer.
//
// the model follows the cablesim naming: bodies "load", "uav0".."uav{n-1}", spatial tendons
// "cable<i>" (or rope bodies/geoms named "cable<i>_..."), actuators "uav<i>_rotor<k>" acting
// on a site at the rotor. frames are a pure function of (qpos, mocap, Overlay): rendering the
// same state twice gives the same pixels.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "render/overlay.h"
#include "render/video_options.h"

namespace cablesim::render {

class Renderer {
 public:
  // copies the model (the caller's model is not changed). sets GALLIUM_DRIVER=llvmpipe
  // before the first context is made. throws std::invalid_argument for invalid options and
  // std::runtime_error when no OpenGL context can be made.
  Renderer(const mjModel* m, const VideoOptions& opt, const TensionScale& tension = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // renders the state with positions d->qpos and d->mocap_*; other fields of d are not read
  // (kinematics are recomputed, so d may come straight from mj_step).
  // returns width*height*3 bytes RGB, top row first; valid until the next call.
  const std::vector<std::uint8_t>& render(const mjData* d, const Overlay& overlay);
  // the same from a qpos vector (nq values); mocap bodies keep their last pose (initially
  // the model's)
  const std::vector<std::uint8_t>& render_qpos(const double* qpos, const Overlay& overlay);
  // frames that could not be drawn (the GL context could not be made current): the previous
  // frame was returned instead. never throws once constructed.
  long failed_frames() const;

  // pixel (column from the left, row from the top) where the last frame's camera sees the
  // world point p (m); false if p is behind the camera.
  bool project(const double p[3], double* column, double* row) const;

  int width() const;
  int height() const;
  int num_uavs() const;
  int num_cables() const;
  // GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cablesim::render
