// renderer, encoder and options: frames of known states show what they must.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "render/overlay.h"
#include "render/renderer.h"
#include "render/video_encoder.h"
#include "render/video_options.h"
#include "tests/render/test_model.h"
#include "tests/render/video_probe.h"

namespace cablesim::render {
namespace {

using Model = std::unique_ptr<mjModel, void (*)(mjModel*)>;
using Data = std::unique_ptr<mjData, void (*)(mjData*)>;

struct Scene {
  Model m{test::load_model(test::test_mjcf(4)), mj_deleteModel};
  Data d{mj_makeData(m.get()), mj_deleteData};
  Scene() { mj_forward(m.get(), d.get()); }
  const double* body_pos(const char* name) const {
    return d->xpos + 3 * mj_name2id(m.get(), mjOBJ_BODY, name);
  }
};

VideoOptions small(CameraMode cam = CameraMode::follow) {
  VideoOptions o;
  o.width = 320;
  o.height = 240;
  o.camera = cam;
  return o;
}

struct Rgb {
  int r, g, b;
};
Rgb pixel(const std::vector<std::uint8_t>& img, int w, int col, int row) {
  const std::size_t i = 3 * (static_cast<std::size_t>(row) * w + col);
  return {img[i], img[i + 1], img[i + 2]};
}

// the test load is orange (1, 0.45, 0): red clearly above green, green above blue
bool load_coloured(Rgb p) { return p.r > 90 && p.g > 0.25 * p.r && p.g < 0.7 * p.r && p.b < 0.25 * p.r; }

// pixels of a (2*half+1)^2 window around (col, row) that satisfy pred
template <class Pred>
int count_near(const std::vector<std::uint8_t>& img, int w, int h, double col, double row,
               int half, Pred pred) {
  int n = 0;
  for (int y = static_cast<int>(row) - half; y <= static_cast<int>(row) + half; ++y)
    for (int x = static_cast<int>(col) - half; x <= static_cast<int>(col) + half; ++x)
      if (x >= 0 && y >= 0 && x < w && y < h && pred(pixel(img, w, x, y))) ++n;
  return n;
}

TEST(VideoOptions, RejectsBadValues) {
  VideoOptions o;
  EXPECT_NO_THROW(o.validate());
  o.width = 641;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.height = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.fps = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.preset = "quick";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.camera = CameraMode::fixed;
  o.fixed_lookat = o.fixed_position;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_EQ(camera_mode_from_string("top"), CameraMode::top);
  EXPECT_STREQ(to_string(CameraMode::side), "side");
  EXPECT_THROW(camera_mode_from_string("orbit"), std::invalid_argument);
}

TEST(TensionColour, SlackGreyMidGreenLimitRed) {
  TensionScale s;
  s.t_min = 5;
  s.t_max = 45;
  const auto slack = tension_colour(0.0, s);
  EXPECT_FLOAT_EQ(slack[0], slack[1]);
  EXPECT_FLOAT_EQ(slack[1], slack[2]);
  const auto mid = tension_colour(25.0, s);
  EXPECT_GT(mid[1], 0.8f);
  EXPECT_LT(mid[0], 0.05f);
  for (double t : {5.0, 45.0, 60.0}) {
    const auto lim = tension_colour(t, s);
    EXPECT_FLOAT_EQ(lim[0], 1.0f) << t;
    EXPECT_LT(lim[1], 0.05f) << t;
  }
  // closer to a limit = redder
  EXPECT_GT(tension_colour(40.0, s)[0], tension_colour(30.0, s)[0]);
  EXPECT_LT(tension_colour(40.0, s)[1], tension_colour(30.0, s)[1] + 1e-6f);
}

TEST(Renderer, UsesLlvmpipe) {
  Scene s;
  Renderer r(s.m.get(), small());
  EXPECT_NE(r.gl_renderer().find("llvmpipe"), std::string::npos) << r.gl_renderer();
  EXPECT_EQ(r.num_uavs(), 4);
  EXPECT_EQ(r.num_cables(), 4);
}

TEST(Renderer, FrameOfKnownStateShowsTheLoadWhereTheCameraSeesIt) {
  Scene s;
  VideoOptions o = small(CameraMode::fixed);
  o.fixed_position = {4.0, -5.0, 4.0};
  o.fixed_lookat = {0.0, 0.0, 1.0};
  Renderer r(s.m.get(), o);
  const auto img = r.render(s.d.get(), Overlay{});
  ASSERT_EQ(img.size(), 3u * 320 * 240);

  // not blank: many distinct colours
  std::set<int> colours;
  for (std::size_t i = 0; i < img.size(); i += 3)
    colours.insert(img[i] << 16 | img[i + 1] << 8 | img[i + 2]);
  EXPECT_GT(colours.size(), 50u);

  // the load's colour at the projection of its centre, not at the image corners
  double col, row;
  ASSERT_TRUE(r.project(s.body_pos("load"), &col, &row));
  EXPECT_NEAR(col, 160, 20);  // looked at from the fixed camera's target
  EXPECT_GT(count_near(img, 320, 240, col, row, 3, load_coloured), 40);
  EXPECT_EQ(count_near(img, 320, 240, 5, 5, 4, load_coloured), 0);

  // moved load: its colour follows the projection and leaves the old place
  std::vector<double> q(s.d->qpos, s.d->qpos + s.m->nq);
  q[0] += 1.5;  // load free joint x
  q[2] -= 0.4;
  const auto moved = r.render_qpos(q.data(), Overlay{});
  double col2, row2;
  const double p2[3] = {s.body_pos("load")[0] + 1.5, s.body_pos("load")[1],
                        s.body_pos("load")[2] - 0.4};
  ASSERT_TRUE(r.project(p2, &col2, &row2));
  ASSERT_GT(std::hypot(col2 - col, row2 - row), 25.0);
  EXPECT_GT(count_near(moved, 320, 240, col2, row2, 3, load_coloured), 40);
  EXPECT_LT(count_near(moved, 320, 240, col, row, 3, load_coloured), 5);
}

TEST(Renderer, EveryCameraKeepsEveryUavInView) {
  Scene s;
  // spread the formation: UAV 2 far away and high
  std::vector<double> q(s.d->qpos, s.d->qpos + s.m->nq);
  const int j2 = s.m->jnt_qposadr[s.m->body_jntadr[mj_name2id(s.m.get(), mjOBJ_BODY, "uav2")]];
  q[j2 + 0] -= 6.0;
  q[j2 + 2] += 3.0;
  for (CameraMode cam : {CameraMode::follow, CameraMode::top, CameraMode::side}) {
    Renderer r(s.m.get(), small(cam));
    r.render_qpos(q.data(), Overlay{});
    mjData* d = s.d.get();
    mju_copy(d->qpos, q.data(), s.m->nq);
    mj_kinematics(s.m.get(), d);
    for (const char* b : {"load", "uav0", "uav1", "uav2", "uav3"}) {
      double col, row;
      ASSERT_TRUE(r.project(s.body_pos(b), &col, &row)) << to_string(cam) << " " << b;
      EXPECT_GT(col, 0) << to_string(cam) << " " << b;
      EXPECT_LT(col, 320) << to_string(cam) << " " << b;
      EXPECT_GT(row, 0) << to_string(cam) << " " << b;
      EXPECT_LT(row, 240) << to_string(cam) << " " << b;
    }
  }
}

TEST(Renderer, SameStateSameFramesAndRotorsTurnWithTime) {
  Scene s;
  Renderer r(s.m.get(), small());
  Overlay ov;
  ov.time = 0.5;
  const auto a = r.render(s.d.get(), ov);
  const auto b = r.render(s.d.get(), ov);
  EXPECT_EQ(a, b);
  // a later instant, same positions: only rotor blades (and the time text) change
  ov.time = 0.5 + 1.0 / 30;
  const auto c = r.render(s.d.get(), ov);
  double col, row;
  ASSERT_TRUE(r.project(s.body_pos("uav1"), &col, &row));
  int changed_near_uav = 0, changed_far = 0;
  for (int y = 40; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * 320 + x);
      if (a[i] == c[i] && a[i + 1] == c[i + 1] && a[i + 2] == c[i + 2]) continue;
      bool near = false;
      for (const char* u : {"uav0", "uav1", "uav2", "uav3"}) {
        double uc, ur;
        r.project(s.body_pos(u), &uc, &ur);
        near = near || std::hypot(x - uc, y - ur) < 15;
      }
      (near ? changed_near_uav : changed_far)++;
    }
  EXPECT_GT(changed_near_uav, 5);
  EXPECT_EQ(changed_far, 0);
}

TEST(Renderer, CablesColouredByTension) {
  Scene s;
  VideoOptions o = small(CameraMode::fixed);
  o.width = 480;
  o.height = 360;
  o.fixed_position = {0.0, -5.0, 2.0};
  o.fixed_lookat = {0.0, 0.0, 2.0};
  TensionScale ts;
  ts.t_min = 5;
  ts.t_max = 45;
  Renderer r(s.m.get(), o, ts);
  Overlay ov;
  ov.cable_tension = {44.0, 25.0, 0.0, 25.0};  // cable0 near its limit, cable2 slack
  const auto img = r.render(s.d.get(), ov);
  // cable i runs from uav<i>'s hook to attach<i>; sample its middle
  auto middle = [&](int i, double* col, double* row) {
    const int t = mj_name2id(s.m.get(), mjOBJ_TENDON, ("cable" + std::to_string(i)).c_str());
    const int adr = s.d->ten_wrapadr[t];
    double mid[3];
    for (int k = 0; k < 3; ++k)
      mid[k] = 0.5 * (s.d->wrap_xpos[3 * adr + k] + s.d->wrap_xpos[3 * (adr + 1) + k]);
    ASSERT_TRUE(r.project(mid, col, row));
  };
  double c0, r0, c2, r2;
  middle(0, &c0, &r0);
  middle(2, &c2, &r2);
  auto red = [](Rgb p) { return p.r > 120 && p.g < 0.45 * p.r && p.b < 0.45 * p.r; };
  auto grey = [](Rgb p) {
    return p.r > 40 && std::abs(p.r - p.g) < 12 && std::abs(p.g - p.b) < 12;
  };
  EXPECT_GT(count_near(img, 480, 360, c0, r0, 2, red), 2);
  EXPECT_EQ(count_near(img, 480, 360, c2, r2, 2, red), 0);
  EXPECT_GT(count_near(img, 480, 360, c2, r2, 2, grey), 2);
  // the same cable 0 at mid-range tension is no longer red
  ov.cable_tension[0] = 25.0;
  const auto mid = r.render(s.d.get(), ov);
  EXPECT_EQ(count_near(mid, 480, 360, c0, r0, 2, red), 0);
}

TEST(Renderer, RopeCablesColouredByTension) {
  // a rope cable: a chain of bodies "cable0_seg<k>" hanging from the load
  const std::string xml = R"(<mujoco>
  <worldbody>
    <light pos="0 0 10" dir="0 0 -1" directional="true"/>
    <body name="load" pos="0 0 0.5"><freejoint/>
      <geom name="load_geom" type="box" size="0.3 0.3 0.1" rgba="1 0.45 0 1"/>
      <body name="cable0_seg0" pos="0 0 0.1">
        <joint type="ball"/><geom type="capsule" fromto="0 0 0 0 0 0.5" size="0.02" rgba="0.5 0.5 0.5 1"/>
        <body name="cable0_seg1" pos="0 0 0.5">
          <joint type="ball"/><geom type="capsule" fromto="0 0 0 0 0 0.5" size="0.02" rgba="0.5 0.5 0.5 1"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>)";
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(test::load_model(xml), mj_deleteModel);
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m.get()), mj_deleteData);
  mj_forward(m.get(), d.get());
  VideoOptions o = small(CameraMode::fixed);
  o.fixed_position = {0.0, -3.0, 1.2};
  o.fixed_lookat = {0.0, 0.0, 1.1};
  Renderer r(m.get(), o, {0.05, 5, 45});
  EXPECT_EQ(r.num_cables(), 1);
  EXPECT_EQ(r.num_uavs(), 0);
  Overlay ov;
  ov.cable_tension = {44.0};
  const auto img = r.render(d.get(), ov);
  const double on_rope[3] = {0.0, 0.0, 1.1};
  double c, w;
  ASSERT_TRUE(r.project(on_rope, &c, &w));
  auto red = [](Rgb p) { return p.r > 120 && p.g < 0.45 * p.r && p.b < 0.45 * p.r; };
  EXPECT_GT(count_near(img, 320, 240, c, w, 2, red), 4);
  ov.cable_tension = {25.0};
  EXPECT_EQ(count_near(r.render(d.get(), ov), 320, 240, c, w, 2, red), 0);
}

TEST(Renderer, ReferenceGhostAndPredictedPathAreDrawn) {
  Scene s;
  VideoOptions o = small(CameraMode::fixed);
  o.fixed_position = {0.0, -7.0, 3.0};
  o.fixed_lookat = {0.0, 0.0, 1.5};
  Renderer r(s.m.get(), o);
  Overlay plain;
  const auto before = r.render(s.d.get(), plain);

  Overlay ov;
  ov.has_reference = true;
  ov.ref_position = {-1.6, 0.0, 0.6};  // CoM; the test load's CoM is 5 cm off its centre
  ov.ref_quaternion = {1, 0, 0, 0};
  ov.path_nodes = 5;
  for (int k = 0; k < 5; ++k) ov.load_path.insert(ov.load_path.end(), {1.0 + 0.2 * k, -0.5, 2.0});
  const auto after = r.render(s.d.get(), ov);

  // ghost: the reference box blends the load's orange into the floor at its projection
  const double ghost_centre[3] = {-1.65, 0.0, 0.6};
  double gc, gr;
  ASSERT_TRUE(r.project(ghost_centre, &gc, &gr));
  auto orange_tint = [](Rgb p) { return p.r > p.b + 25 && p.r > p.g + 10; };
  EXPECT_EQ(count_near(before, 320, 240, gc, gr, 2, orange_tint), 0);
  EXPECT_GT(count_near(after, 320, 240, gc, gr, 2, orange_tint), 15);
  // translucent: not the opaque load colour
  auto opaque = [&](Rgb p) { return load_coloured(p) && p.r > 200; };
  EXPECT_EQ(count_near(after, 320, 240, gc, gr, 2, opaque), 0);

  // path: red line at the midpoint of its second segment
  const double on_path[3] = {1.3, -0.5, 2.0};
  double pc, pr;
  ASSERT_TRUE(r.project(on_path, &pc, &pr));
  auto path_red = [](Rgb p) { return p.r > 150 && p.g < 60 && p.b < 60; };
  EXPECT_EQ(count_near(before, 320, 240, pc, pr, 2, path_red), 0);
  EXPECT_GT(count_near(after, 320, 240, pc, pr, 2, path_red), 2);
}

TEST(Renderer, OverlayTextAppearsTopLeft) {
  Scene s;
  Renderer r(s.m.get(), small());
  Overlay ov;
  const auto none = r.render(s.d.get(), ov);
  ov.pos_err = 0.123;
  ov.att_err_deg = 4.5;
  ov.margin_min = 0.25;
  const auto text = r.render(s.d.get(), ov);
  // two more text lines below "time": pixels change in the top-left band only there
  int changed = 0;
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 200; ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * 320 + x);
      changed += none[i] != text[i];
    }
  EXPECT_GT(changed, 50);
}

TEST(VideoEncoder, WritesTheFramesAtTheAskedSize) {
  const std::string path = testing::TempDir() + "encoder_test.mp4";
  {
    VideoEncoder enc(path, 64, 48, 25);
    std::vector<std::uint8_t> frame(64 * 48 * 3);
    for (int j = 0; j < 17; ++j) {
      for (std::size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<std::uint8_t>(i + 7 * j);
      ASSERT_EQ(enc.write(frame.data()), EncodeStatus::ok);
    }
    EXPECT_EQ(enc.finish(), 0);
    EXPECT_EQ(enc.frames_written(), 17);
    EXPECT_EQ(enc.write(frame.data()), EncodeStatus::finished);
  }
  const test::VideoInfo info = test::probe(path);
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.height, 48);
  EXPECT_EQ(info.frames, 17);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pix_fmt, "yuv420p");
  std::filesystem::remove(path);
}

TEST(VideoEncoder, RejectsOddSizesAndReportsFfmpegFailure) {
  EXPECT_THROW(VideoEncoder("x.mp4", 63, 48, 25), std::invalid_argument);
  VideoEncoder enc(testing::TempDir() + "no_such_dir/x.mp4", 64, 48, 25);
  std::vector<std::uint8_t> frame(64 * 48 * 3, 100);
  for (int j = 0; j < 3; ++j) enc.write(frame.data());  // may or may not see the pipe close
  EXPECT_NE(enc.finish(), 0);
}

}  // namespace
}  // namespace cablesim::render
