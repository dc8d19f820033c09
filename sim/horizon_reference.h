// the NMPC's reference over its horizon along a moving trajectory, consistent
// with the load's dynamics at every node (docs/reference.md), and the cable
// forces at rest it keeps the internal part of. used by the closed loop and
// timed by bench/bench_reference.cc.
#pragma once

#include <vector>

#include "controller/nmpc/consistent_reference.h"
#include "controller/nmpc/nmpc.h"
#include "scenarios/scenario.h"
#include "sim/reference.h"

namespace cablesim::sim {

// s: the time step of the central differences along the trajectory
constexpr double kDifferenceStep = 0.01;

// the forces of the cables on the load at rest (N, load frame): the static
// tensions along the initial directions (the internal forces the team starts with)
std::vector<Vec3> rest_forces(const scenario::Scenario& s);

// every node k = 0..N of ref (N = ref.u.size()) at time t + k h (s): the
// consistent state and input of the trajectory's motion there, its position
// moved by shift (m, world; the integral action). never allocates.
void consistent_horizon(const ReferenceTrajectory& traj, nmpc::ConsistentReference& cr, double t, double h,
                        const Vec3& shift, nmpc::Reference& ref);

}  // namespace cablesim::sim
