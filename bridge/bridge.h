// the bridge: what the controllers may know of the simulated world. reads
// MuJoCo's free-joint states (qpos, qvel and the qacc of the last forward) and
// hands the NMPC and the inner loops plain Eigen structs, never MuJoCo types.
//
// frames and units: world z up; p, v, a in m, m/s, m/s^2 (world); quaternions
// w x y z, body (or load) to world; load angular velocity and acceleration in
// the load frame (rad/s, rad/s^2); UAV angular velocity in its body frame.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "controller/geometric.h"
#include "common/so3.h"
#include "models/index.h"
#include "scenarios/scenario.h"

namespace cablesim::bridge {

struct LoadState {
  Vec3 p = Vec3::Zero();          // m, world, centre of mass
  Vec3 v = Vec3::Zero();          // m/s, world, centre of mass
  Vec4 q = Vec4(1, 0, 0, 0);      // load to world
  Vec3 omega = Vec3::Zero();      // rad/s, load frame
  Vec3 omega_dot = Vec3::Zero();  // rad/s^2, load frame
};

// the straight cable from UAV i's centre of mass to its attach point
struct CableState {
  Vec3 s = Vec3(0, 0, -1);        // unit direction, UAV to attach point, world
  Vec3 r = Vec3::Zero();          // rad/s, world, angular velocity normal to s: s_dot = r x s
  Vec3 r_dot = Vec3::Zero();      // rad/s^2, world, time derivative of r
  double span = 0;                // m, straight distance UAV to attach point
  double span_rate = 0;           // m/s
};

struct Measurement {
  double t = 0;                                // s
  LoadState load;
  std::vector<CableState> cables;              // per UAV
  std::vector<controller::State> uavs;         // per UAV, full rigid-body state
};

class Bridge {
 public:
  // resolves joint addresses and the load geometry; allocates the measurement
  Bridge(const mjModel* m, const models::ModelIndex& ix, const scenario::Scenario& s);

  // fills out from qpos, qvel and qacc; never allocates
  void measure(const mjData* d, Measurement& out) const;
  Measurement make_measurement() const;

  int n_uavs() const { return static_cast<int>(uav_qpos_.size()); }
  const Vec3& com_offset() const { return com_; }          // m, load frame
  const Vec3& attach(int i) const { return attach_[i]; }   // m, load frame, from the frame origin

 private:
  int load_qpos_, load_qvel_;
  std::vector<int> uav_qpos_, uav_qvel_;
  Vec3 com_;
  std::vector<Vec3> attach_;
};

}  // namespace cablesim::bridge
