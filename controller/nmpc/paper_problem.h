// the paper's problem, as the tests and bench_nmpc fly it: the 4-UAV load,
// the n-UAV ring that scales it, the load at rest, and the manoeuvre's set
// point (the load flown from rest at the origin to a pose 11.9 m away).
#pragma once

#include <Eigen/Core>

#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/params.h"

namespace cablesim::nmpc {

// 4 kg load, four 1 kg UAVs on 4 m cables attached at 1 m from the CoM every
// 90 deg (45, 135, 225, 315 deg), the paper's inertia; the rest default
NmpcParams paper_params();
// n UAVs on 4 m cables evenly spread on a circle around the CoM, 1 kg of load
// per UAV. the radius keeps neighbouring vertical cables 1.3 m apart (at least
// 1 m radius), so the rest state respects the 1 m UAV-cable distance; the
// inertia is the paper's load scaled with mass and radius^2.
NmpcParams ring_params(int n);
// ambient state (layout.h) of the load at rest at the origin with identity
// attitude and vertical cables (allocates)
Eigen::VectorXd rest_state(int n);
// the manoeuvre's set point: load position (m, world) and attitude (unit
// quaternion w, x, y, z, load -> world)
Vec3 paper_target_position();
Vec4 paper_target_attitude();
// the set point at every node with every cable tension (N) (allocates)
Reference paper_reference(const NmpcParams& p, double tension);

}  // namespace cablesim::nmpc
