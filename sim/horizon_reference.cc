#include "sim/horizon_reference.h"

namespace cablesim::sim {

std::vector<Vec3> rest_forces(const scenario::Scenario& s) {
  const std::vector<double> t = scenario::static_cable_tensions(s);
  const auto& q = s.load.quaternion;
  const Mat3 R = quat_to_rot(Vec4(q[0], q[1], q[2], q[3]).normalized());
  std::vector<Vec3> f;
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    Vec3 d(0, 0, -1);
    if (!s.initial_cable_directions.empty()) {
      const auto& a = s.initial_cable_directions[i];
      d = Vec3(a[0], a[1], a[2]).normalized();
    }
    f.push_back(-t[i] * (R.transpose() * d));
  }
  return f;
}

void consistent_horizon(const ReferenceTrajectory& traj, nmpc::ConsistentReference& cr, double t, double h,
                        const Vec3& shift, nmpc::Reference& ref) {
  const double e = kDifferenceStep;
  const int N = static_cast<int>(ref.u.size());
  // the trajectory around one node: at -2e, -e, 0, e, 2e
  nmpc::LoadMotion motion[5];
  for (int k = 0; k <= N; ++k) {
    for (int j = 0; j < 5; ++j) {
      const PoseRef pr = traj.at(t + k * h + (j - 2) * e);
      motion[j] = {pr.p + shift, pr.v, pr.a, pr.q, pr.w, pr.wdot};
    }
    cr.node(motion, e, ref.x[k], k < N ? &ref.u[k] : nullptr);
  }
}

}  // namespace cablesim::sim
