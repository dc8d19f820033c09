// the measured state of the load-cable system, typed, and its ambient vector
// (layout.h) as Nmpc::feedback and Nmpc::reset take it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/so3.h"

namespace cablesim::nmpc {

struct MeasuredCable {
  Vec3 s = Vec3(0, 0, -1);     // unit direction, UAV -> attach point (world)
  Vec3 r = Vec3::Zero();       // angular velocity, s_dot = r x s (rad/s, world)
  Vec3 rdot = Vec3::Zero();    // angular acceleration, time derivative of r (rad/s^2, world)
};

struct MeasuredState {
  // n cables (allocates: configuration time); the load at rest at the origin,
  // identity attitude, vertical cables
  explicit MeasuredState(int n);

  Vec3 p = Vec3::Zero();        // load CoM position (m, world)
  Vec3 v = Vec3::Zero();        // load CoM velocity (m/s, world)
  Vec4 q = Vec4(1, 0, 0, 0);    // load attitude (w, x, y, z), load -> world
  Vec3 omega = Vec3::Zero();    // load angular velocity (rad/s, load frame)
  std::vector<MeasuredCable> cables;

  int num_cables() const { return static_cast<int>(cables.size()); }
  // into / from the ambient vector x of nx(num_cables()) entries (checked by
  // the caller; allocation-free, values copied as they are: no normalisation)
  void pack(Eigen::Ref<Eigen::VectorXd> x) const;
  void unpack(const Eigen::Ref<const Eigen::VectorXd>& x);
};

}  // namespace cablesim::nmpc
