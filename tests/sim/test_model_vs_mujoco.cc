// the NMPC's load-cable model against MuJoCo: the UAVs are pushed by the
// thrust vectors the model implies (thrust equation, with m_i on gravity), and
// the simulated load must follow the model's open-loop prediction. this is the
// proof that the paper's equations were transcribed correctly.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/adapters.h"
#include "controller/nmpc/layout.h"
#include "controller/nmpc/measured_state.h"
#include "controller/nmpc/model.h"
#include "controller/nmpc/uav_reference.h"
#include "scenarios/scenario.h"
#include "sim/physics.h"

using namespace cablesim;
namespace L = nmpc::layout;

namespace {

// drives MuJoCo along the model for `seconds` and returns the worst position
// (m) and attitude (rad) error of the load's centre of mass
void compare(const std::string& yaml, double seconds, double& pos_err, double& att_err) {
  const auto s = scenario::load_string(yaml, "model_vs_mujoco.yaml");
  sim::Physics phys(s);
  const mjModel* m = phys.model();
  mjData* d = phys.data();
  const auto& ix = phys.index();
  const int n = ix.n_uavs();
  const nmpc::ModelParams mp = sim::nmpc_params(s).model;
  const nmpc::LoadCableModel model(mp);
  nmpc::Rk4 rk4(model, 1);

  // the model's initial state: the scenario's, at rest
  Eigen::VectorXd x = Eigen::VectorXd::Zero(L::nx(n)), xn = x, xdot = x, u = Eigen::VectorXd::Zero(L::nu(n));
  const Vec4 q0(s.load.quaternion[0], s.load.quaternion[1], s.load.quaternion[2], s.load.quaternion[3]);
  const Vec3 com = Vec3(s.load.position[0], s.load.position[1], s.load.position[2]) +
                   quat_to_rot(q0) * Vec3(s.load.com_offset[0], s.load.com_offset[1], s.load.com_offset[2]);
  nmpc::MeasuredState state(n);
  state.p = com;
  state.q = q0;
  for (int i = 0; i < n; ++i) {
    const auto& dir = s.initial_cable_directions[i];
    state.cables[i].s = Vec3(dir[0], dir[1], dir[2]);
  }
  state.pack(x);
  const double dt = m->opt.timestep;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  pos_err = att_err = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    // a varied input: unequal, oscillating tensions and cable jerks
    for (int i = 0; i < n; ++i) {
      u[L::t(i)] = mp.load_mass * 9.81 / n * (1.0 + 0.15 * std::sin(3 * t + i));
      u.segment<3>(L::c(i)) = Vec3(0.8 * std::sin(2 * t + i), 0.6 * std::cos(3 * t - i), 0.2 * std::sin(t));
    }
    model.dynamics(x, u, xdot);
    // every UAV gets the model's thrust vector as a force at its centre of mass
    for (int i = 0; i < n; ++i) {
      const auto kin = nmpc::uav_kinematics(mp, x, u, xdot.segment<3>(L::kV), xdot.segment<3>(L::kW), i);
      for (int j = 0; j < 3; ++j) d->xfrc_applied[6 * ix.uav_body[i] + j] = kin.f[j];
    }
    ASSERT_EQ(phys.forward(), sim::StepStatus::ok);
    const Vec3 p = Vec3(d->xipos + 3 * ix.load_body);
    const Vec4 q(d->xquat[4 * ix.load_body], d->xquat[4 * ix.load_body + 1], d->xquat[4 * ix.load_body + 2],
                 d->xquat[4 * ix.load_body + 3]);
    state.unpack(x);
    pos_err = std::max(pos_err, (p - state.p).norm());
    att_err = std::max(att_err, quat_angle(q, state.q));
    ASSERT_EQ(phys.integrate(), sim::StepStatus::ok);
    rk4.integrate(x, u, dt, xn);
    x = xn;
  }
  EXPECT_EQ(phys.warnings().total(), 0);
}

}  // namespace

TEST(ModelVsMujoco, PaperLoadFollowsThePredictionForOneSecond) {
  std::string yaml = "name: m\n"
                     "load: {mass: 4.0, shape: {type: box, size: [1.414, 1.414, 0.2]}, inertia: [0.68, 0.68, 1.33]}\n"
                     "uavs:\n"
                     "  - {attach: [0.707, 0.707, 0]}\n  - {attach: [-0.707, 0.707, 0]}\n"
                     "  - {attach: [-0.707, -0.707, 0]}\n  - {attach: [0.707, -0.707, 0]}\n";
  double pos = 0, att = 0;
  compare(yaml, 1.0, pos, att);
  EXPECT_LT(pos, 0.01);
  EXPECT_LT(att, M_PI / 180);
  std::printf("4 UAVs: worst load error over 1 s: %.2e m, %.2e deg\n", pos, att * 180 / M_PI);
}

TEST(ModelVsMujoco, OffsetCentreOfMassTiltedStartSixCables) {
  // a CoM offset, tilted cables and unequal lengths exercise every term
  std::string yaml = "name: m\n"
                     "load: {mass: 3.0, shape: {type: cylinder, size: [2.0, 2.0, 0.3]}, com_offset: [0.1, -0.05, -0.05],"
                     " quaternion: [0.9848, 0.1736, 0, 0]}\n"
                     "uavs: {ring: {count: 6, radius: 1.0, height: 0.15, cable_length: 3.0}}\n"
                     "uav: {mass: 0.8}\n";
  yaml += "initial_cable_directions: [";
  for (int i = 0; i < 6; ++i) {
    const double a = M_PI / 6 + i * M_PI / 3;
    const Vec3 dir = Vec3(-0.3 * std::cos(a), -0.3 * std::sin(a), -1).normalized();  // UAVs spread outward
    yaml += (i ? ", [" : "[") + std::to_string(dir.x()) + ", " + std::to_string(dir.y()) + ", " + std::to_string(dir.z()) + "]";
  }
  yaml += "]\n";
  double pos = 0, att = 0;
  compare(yaml, 1.0, pos, att);
  EXPECT_LT(pos, 0.01);
  EXPECT_LT(att, M_PI / 180);
  std::printf("6 UAVs: worst load error over 1 s: %.2e m, %.2e deg\n", pos, att * 180 / M_PI);
}
