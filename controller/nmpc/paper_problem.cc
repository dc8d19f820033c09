#include "controller/nmpc/paper_problem.h"

#include <algorithm>
#include <cmath>

#include "controller/nmpc/layout.h"

namespace cablesim::nmpc {

NmpcParams paper_params() {
  NmpcParams p;
  p.model.load_mass = 4.0;
  p.model.load_inertia = Vec3(0.68, 0.68, 1.33).asDiagonal();
  for (int i = 0; i < 4; ++i) {
    const double a = M_PI / 4 + i * M_PI / 2;
    p.model.attach.push_back(Vec3(std::cos(a), std::sin(a), 0.0));
    p.model.cable_length.push_back(4.0);
    p.model.uav_mass.push_back(1.0);
  }
  return p;
}

NmpcParams ring_params(int n) {
  NmpcParams p;
  const double radius = std::max(1.0, 0.65 / std::sin(M_PI / n));
  p.model.load_mass = 1.0 * n;
  p.model.load_inertia =
      (p.model.load_mass / 4.0 * radius * radius * Vec3(0.68, 0.68, 1.33)).asDiagonal();
  for (int i = 0; i < n; ++i) {
    const double a = M_PI / n + i * 2 * M_PI / n;
    p.model.attach.push_back(radius * Vec3(std::cos(a), std::sin(a), 0.0));
    p.model.cable_length.push_back(4.0);
    p.model.uav_mass.push_back(1.0);
  }
  return p;
}

Eigen::VectorXd rest_state(int n) {
  using namespace layout;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nx(n));
  x[kQ] = 1.0;
  for (int i = 0; i < n; ++i) x.segment<3>(s(i)) = Vec3(0, 0, -1);
  return x;
}

Vec3 paper_target_position() { return Vec3(10, 3, 5); }

Vec4 paper_target_attitude() { return Vec4(0.6533, 0.2706, -0.2706, 0.6533).normalized(); }

Reference paper_reference(const NmpcParams& p, double tension) {
  Reference ref(p);
  ref.set_constant(paper_target_position(), paper_target_attitude(), tension);
  return ref;
}

}  // namespace cablesim::nmpc
