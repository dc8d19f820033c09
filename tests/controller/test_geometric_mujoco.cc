// closed-loop tests of the geometric inner loop in MuJoCo: a single UAV without
// a load, and four UAVs holding the foundation scenario's load.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "controller/geometric.h"
#include "models/index.h"
#include "models/mjcf.h"
#include "scenarios/scenario.h"

using namespace cablesim;
using namespace cablesim::controller;

namespace {

constexpr double kG = 9.81;

Vehicle vehicle_of(const scenario::UavSpec& u) {
  Vehicle v;
  v.mass = u.mass;
  v.inertia = Vec3(u.inertia[0], u.inertia[1], u.inertia[2]);
  v.arm_length = u.arm_length;
  v.rotor_max_thrust = u.rotor_max_thrust;
  v.yaw_moment_coefficient = u.yaw_moment_coefficient;
  return v;
}

// a compiled model with its data and the free joints / rotors of its UAVs
class Sim {
 public:
  Sim(const std::string& xml, int n_uavs) : m_(models::compile_mjcf(xml)), d_(mj_makeData(m_)) {
    for (int i = 0; i < n_uavs; ++i) {
      const std::string u = "uav" + std::to_string(i);
      const int body = mj_name2id(m_, mjOBJ_BODY, u.c_str());
      const int jnt = m_->body_jntadr[body];
      qpos_.push_back(m_->jnt_qposadr[jnt]);
      qvel_.push_back(m_->jnt_dofadr[jnt]);
      std::array<int, 4> r{};
      for (int k = 0; k < 4; ++k)
        r[k] = mj_name2id(m_, mjOBJ_ACTUATOR, (u + "_rotor" + std::to_string(k)).c_str());
      rotor_.push_back(r);
    }
    mj_forward(m_, d_);
  }
  ~Sim() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  Sim(const Sim&) = delete;
  Sim& operator=(const Sim&) = delete;

  // free joint: position and linear velocity world, angular velocity body frame
  State state(int i) const {
    const double* q = d_->qpos + qpos_[i];
    const double* v = d_->qvel + qvel_[i];
    State s;
    s.p = Vec3(q[0], q[1], q[2]);
    s.q = Vec4(q[3], q[4], q[5], q[6]);
    s.v = Vec3(v[0], v[1], v[2]);
    s.omega = Vec3(v[3], v[4], v[5]);
    return s;
  }
  void set_state(int i, const State& s) {
    double* q = d_->qpos + qpos_[i];
    double* v = d_->qvel + qvel_[i];
    for (int k = 0; k < 3; ++k) {
      q[k] = s.p[k];
      v[k] = s.v[k];
      v[3 + k] = s.omega[k];
    }
    for (int k = 0; k < 4; ++k) q[3 + k] = s.q[k];
    mj_forward(m_, d_);
  }
  void set_rotors(int i, const Vec4& f) {
    for (int k = 0; k < 4; ++k) d_->ctrl[rotor_[i][k]] = f[k];
  }
  void step() { mj_step(m_, d_); }
  double dt() const { return m_->opt.timestep; }
  double time() const { return d_->time; }
  const mjModel* model() const { return m_; }
  const mjData* data() const { return d_; }

 private:
  mjModel* m_;
  mjData* d_;
  std::vector<int> qpos_, qvel_;
  std::vector<std::array<int, 4>> rotor_;
};

// fly one UAV for `duration` s: the controller runs at its rate (zero-order hold),
// `ref(t)` gives the reference, `probe(t, state, out)` sees every control step
void fly(Sim& sim, GeometricController& c, double duration,
         const std::function<Reference(double)>& ref,
         const std::function<void(double, const State&, const Output&)>& probe) {
  const int every = std::max(1, static_cast<int>(std::lround(1.0 / (c.params().rate * sim.dt()))));
  const long steps = std::lround(duration / sim.dt());
  Output out;
  for (long s = 0; s < steps; ++s) {
    if (s % every == 0) {
      const double t = sim.time();
      const State x = sim.state(0);
      c.step(x, ref(t), out);
      sim.set_rotors(0, out.allocation.rotor_thrust);
      probe(t, x, out);
    }
    sim.step();
  }
}

std::string single_uav() {
  return models::single_uav_mjcf(scenario::UavSpec(), 0.001);
}

}  // namespace

TEST(GeometricMujoco, HoverHoldsPosition) {
  Sim sim(single_uav(), 1);
  Params p;
  GeometricController c(p);
  // hover at a point with a heading that is not the x axis, released with a
  // small attitude and rate disturbance (3 deg tilt, 0.1 rad yaw, 0.3 rad/s)
  State x0;
  x0.p = Vec3(0.5, -0.3, 2.0);
  x0.q = quat_mul(quat_exp(Vec3(0, 0, 0.9)), quat_exp(Vec3(0.04, -0.035, 0)));
  x0.omega = Vec3(0.3, 0.2, -0.1);
  sim.set_state(0, x0);
  Reference r;
  r.p = x0.p;
  r.yaw = 0.8;
  double max_err = 0, final_err = 0, final_att = 0;
  fly(sim, c, 10.0, [&](double) { return r; },
      [&](double, const State& x, const Output& o) {
        max_err = std::max(max_err, (x.p - r.p).norm());
        final_err = (x.p - r.p).norm();
        final_att = quat_angle(x.q, o.q_d);
      });
  std::printf("[hover] max position error %.3e m, after 10 s %.1e m, attitude error %.1e rad, "
              "saturated %lu (yaw given up %lu)\n",
              max_err, final_err, final_att, static_cast<unsigned long>(c.counters().saturated),
              static_cast<unsigned long>(c.counters().yaw_reduced));
  EXPECT_LT(max_err, 0.01);
  EXPECT_LT(final_err, 1e-4);
  // the 0.1 rad yaw error asks for more yaw moment than the rotors have: only yaw gives
  EXPECT_EQ(c.counters().saturated, c.counters().yaw_reduced);
  EXPECT_EQ(c.counters().roll_pitch_reduced, 0u);
}

TEST(GeometricMujoco, OneMetreStepsSettleWithSmallOvershoot) {
  Params p;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      Sim sim(single_uav(), 1);
      GeometricController c(p);
      Reference r;
      r.p[axis] = sign;
      double peak = 0, settle = 0, off_axis = 0;
      fly(sim, c, 6.0, [&](double) { return r; },
          [&](double t, const State& x, const Output&) {
            peak = std::max(peak, sign * x.p[axis]);
            // 2 % band around the goal, all axes
            if ((x.p - r.p).norm() > 0.02) settle = t;
            Vec3 e = x.p - r.p;
            e[axis] = 0;
            off_axis = std::max(off_axis, e.norm());
          });
      const double overshoot = 100.0 * (peak - 1.0);
      std::printf("[step %c%c] overshoot %.1f %%, 2%% settling %.2f s, off-axis %.2e m, saturated %lu\n",
                  sign > 0 ? '+' : '-', "xyz"[axis], overshoot, settle, off_axis,
                  static_cast<unsigned long>(c.counters().saturated));
      EXPECT_LT(overshoot, 20.0) << "xyz"[axis];
      EXPECT_LT(settle, 3.0) << "xyz"[axis];
      // the thrust projection f = b . R e3 climbs a few cm while the UAV tilts
      EXPECT_LT(off_axis, 0.1) << "xyz"[axis];
    }
  }
}

TEST(GeometricMujoco, LargeStepSaturatesAndRecovers) {
  // 10 m up: the thrust request exceeds four rotors, is clipped and counted
  Sim sim(single_uav(), 1);
  GeometricController c{Params()};
  Reference r;
  r.p = Vec3(0, 0, 10);
  double max_rotor = 0, min_rotor = 1e9;
  fly(sim, c, 8.0, [&](double) { return r; },
      [&](double, const State&, const Output& o) {
        max_rotor = std::max(max_rotor, o.allocation.rotor_thrust.maxCoeff());
        min_rotor = std::min(min_rotor, o.allocation.rotor_thrust.minCoeff());
      });
  const double err = (sim.state(0).p - r.p).norm();
  std::printf("[10 m step] saturated steps %lu (thrust %lu), final error %.2e m\n",
              static_cast<unsigned long>(c.counters().saturated),
              static_cast<unsigned long>(c.counters().thrust_adjusted), err);
  EXPECT_GT(c.counters().saturated, 10u);
  EXPECT_GT(c.counters().thrust_adjusted, 10u);
  EXPECT_LE(max_rotor, 12.0);
  EXPECT_GE(min_rotor, 0.0);
  EXPECT_LT(err, 0.02);
}

TEST(GeometricMujoco, AttitudeGridConvergesWithoutUnwinding) {
  Params p;
  p.mode = Mode::attitude;
  const double s2 = std::sqrt(0.5);
  // starts: level, tilted, near and at upside down, more than half a turn one way
  // (= less than half the other way), about several axes
  std::vector<Vec4> starts = {
      Vec4(1, 0, 0, 0),
      quat_exp(Vec3(M_PI / 2, 0, 0)),
      quat_exp(Vec3(0, 0.75 * M_PI, 0)),
      Vec4(0, 1, 0, 0),                          // upside down about x
      Vec4(0, 0, 1, 0),                          // upside down about y
      Vec4(0, s2, s2, 0),                        // upside down about the diagonal
      quat_mul(quat_exp(Vec3(0, 0, M_PI / 2)), Vec4(0, 1, 0, 0)),  // upside down, yawed
      quat_exp(Vec3(0.99 * M_PI, 0, 0)),
      quat_exp(Vec3(1.05 * M_PI, 0, 0)),         // 189 deg = 171 deg the other way
      quat_exp(1.2 * M_PI * Vec3(1, -1, 1).normalized()),
      quat_exp(Vec3(0, 0, 0.9 * M_PI)),          // yaw only, nearly half a turn
  };
  const std::vector<Vec4> goals = {
      Vec4(1, 0, 0, 0),
      quat_exp(Vec3(0, 0, M_PI / 2)),
      quat_mul(quat_exp(Vec3(0, 0, -0.6)), quat_exp(Vec3(0.3, -0.4, 0))),
  };
  int runs = 0;
  double worst_final = 0, worst_excess = 0, worst_t = 0;
  for (const Vec4& g : goals) {
    for (const Vec4& q0 : starts) {
      // each case three times: as is, with -q_d, with -q0; all must be the same motion
      std::vector<double> angle[3];
      std::vector<Vec4> path[3];
      for (int variant = 0; variant < 3; ++variant) {
        Sim sim(single_uav(), 1);
        GeometricController c(p);
        State x0;
        x0.q = variant == 2 ? Vec4(-q0) : q0;
        x0.p = Vec3(0, 0, 50);
        sim.set_state(0, x0);
        Reference r;
        r.thrust = p.vehicle.mass * kG;
        r.q_d = variant == 1 ? Vec4(-g) : g;
        fly(sim, c, 4.0, [&](double) { return r; },
            [&](double, const State& x, const Output&) {
              angle[variant].push_back(quat_angle(x.q, g));
              path[variant].push_back(x.q);
            });
        ++runs;
      }
      const std::vector<double>& a = angle[0];
      const double th0 = a.front();
      // no unwinding: the error never grows beyond where it started (up to a small
      // overshoot), and it converges
      const double excess = *std::max_element(a.begin(), a.end()) - th0;
      double t_conv = 0;
      for (size_t k = 0; k < a.size(); ++k)
        if (a[k] > 0.02) t_conv = (k + 1) / p.rate;
      worst_final = std::max(worst_final, a.back());
      worst_excess = std::max(worst_excess, excess);
      worst_t = std::max(worst_t, t_conv);
      EXPECT_LT(excess, 0.05) << "start " << q0.transpose() << " goal " << g.transpose();
      EXPECT_LT(a.back(), 0.005) << "start " << q0.transpose() << " goal " << g.transpose();
      EXPECT_LT(t_conv, 3.5) << "start " << q0.transpose() << " goal " << g.transpose();
      for (int v = 1; v < 3; ++v) {
        ASSERT_EQ(path[v].size(), path[0].size());
        double diff = 0;
        for (size_t k = 0; k < path[0].size(); ++k)
          diff = std::max(diff, std::min((path[v][k] - path[0][k]).norm(), (path[v][k] + path[0][k]).norm()));
        EXPECT_LT(diff, 1e-9) << "variant " << v << " start " << q0.transpose() << " goal " << g.transpose();
      }
    }
  }
  std::printf("[attitude grid] %d runs: worst final error %.2e rad, worst growth above the start %.3f rad, "
              "worst time to 0.02 rad %.2f s\n", runs, worst_final, worst_excess, worst_t);
}

TEST(GeometricMujoco, CircleAtTwoMetresPerSecond) {
  const double radius = 1.0, speed = 2.0, w = speed / radius;
  auto circle = [&](double t) {
    Reference r;
    const double c = std::cos(w * t), s = std::sin(w * t);
    r.p = Vec3(radius * c, radius * s, 1.0);
    r.v = speed * Vec3(-s, c, 0);
    r.a = -speed * w * Vec3(c, s, 0);
    r.j = speed * w * w * Vec3(s, -c, 0);
    return r;
  };
  double max_err[2] = {0, 0};
  for (bool jerk : {true, false}) {
    Sim sim(single_uav(), 1);
    GeometricController c{Params()};
    auto ref = [&](double t) {
      Reference r = circle(t);
      if (!jerk) r.j.reset();
      return r;
    };
    // start on the circle, at its velocity, attitude and rate
    State x0;
    x0.p = circle(0).p;
    x0.v = circle(0).v;
    Output o;
    c.step(x0, ref(0), o);
    x0.q = o.q_d;
    c.step(x0, ref(0), o);
    x0.omega = o.omega_d;
    sim.set_state(0, x0);
    c.reset();
    double sum2 = 0;
    long n = 0;
    double& e_max = max_err[jerk ? 0 : 1];
    fly(sim, c, 4 * M_PI / w, ref, [&](double t, const State& x, const Output&) {
      const double e = (x.p - circle(t).p).norm();
      e_max = std::max(e_max, e);
      sum2 += e * e;
      ++n;
    });
    std::printf("[circle r=%.1f m, %.1f m/s, jerk feedforward %s] max error %.2e m, rms %.2e m, saturated %lu\n",
                radius, speed, jerk ? "on" : "off", e_max, std::sqrt(sum2 / n),
                static_cast<unsigned long>(c.counters().saturated));
  }
  // with the full reference (jerk -> omega_d) under 5 cm; the rate feedforward matters
  EXPECT_LT(max_err[0], 0.05);
  EXPECT_LT(max_err[0], 0.2 * max_err[1]);
}

TEST(GeometricMujoco, FourUavsHoldTheFoundationLoad) {
  const std::string yaml = R"(
name: geometric_hold
duration: 10.0
physics: {timestep: 0.001, integrator: RK4}
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
  inertia: [0.68, 0.68, 1.33]
  position: [0, 0, 0]
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0], cable_length: 4.0}
cable: {model: rigid}
initial_cable_directions: vertical
)";
  const scenario::Scenario sc = scenario::load_string(yaml, "geometric_hold");
  const int n = static_cast<int>(sc.uavs.size());
  ASSERT_EQ(n, 4);
  // with the cable force feedforward, and without it for contrast
  double max_load[2] = {0, 0};
  for (int feedforward = 1; feedforward >= 0; --feedforward) {
    Sim sim(models::build_mjcf(sc), n);
    const int load = mj_name2id(sim.model(), mjOBJ_BODY, "load");
    const Vec3 load0 = Eigen::Map<const Vec3>(sim.data()->xipos + 3 * load);
    std::vector<GeometricController> c;
    std::vector<Reference> r(n);
    for (int i = 0; i < n; ++i) {
      Params p;
      p.vehicle = vehicle_of(sc.uavs[i]);
      c.emplace_back(p);
      r[i].p = sim.state(i).p;
      r[i].yaw = sc.uavs[i].heading;
      // static cable force on the UAV: t_i s_i, the load's weight share pulling down
      if (feedforward) r[i].cable_force = Vec3(0, 0, -sc.load.mass * kG / n);
    }
    const int every = std::lround(1.0 / (c[0].params().rate * sim.dt()));
    const long steps = std::lround(sc.duration / sim.dt());
    double max_uav = 0;
    double& ml = max_load[feedforward];
    Output out;
    for (long s = 0; s < steps; ++s) {
      if (s % every == 0) {
        for (int i = 0; i < n; ++i) {
          const State x = sim.state(i);
          c[i].step(x, r[i], out);
          sim.set_rotors(i, out.allocation.rotor_thrust);
          max_uav = std::max(max_uav, (x.p - r[i].p).norm());
        }
        ml = std::max(ml, (Eigen::Map<const Vec3>(sim.data()->xipos + 3 * load) - load0).norm());
      }
      sim.step();
    }
    unsigned long saturated = 0;
    for (const auto& ci : c) saturated += ci.counters().saturated;
    std::printf("[4 UAVs + load, 10 s, feedforward %s] max load displacement %.2e m, max UAV error %.2e m, "
                "saturated %lu\n", feedforward ? "on" : "off", ml, max_uav, saturated);
    if (feedforward) {
      EXPECT_EQ(saturated, 0u);
    }
  }
  EXPECT_LT(max_load[1], 0.02);
  // without it the UAVs sag under the load like under a disturbance
  EXPECT_GT(max_load[0], 0.1);
}
