#include "common/so3.h"

#include <algorithm>
#include <cmath>

namespace cablesim {

Vec4 rot_to_quat(const Mat3& r) {
  // pick the largest of 4w^2, 4x^2, 4y^2, 4z^2 for a well-conditioned root
  const double tr = r.trace();
  Vec4 q;
  if (tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(std::max(1.0 + tr, 0.0));
    q << 0.25 * s, (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(std::max(1.0 + r(0, 0) - r(1, 1) - r(2, 2), 0.0));
    q << (r(2, 1) - r(1, 2)) / s, 0.25 * s, (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) >= r(2, 2)) {
    const double s = 2.0 * std::sqrt(std::max(1.0 + r(1, 1) - r(0, 0) - r(2, 2), 0.0));
    q << (r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, 0.25 * s, (r(1, 2) + r(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(std::max(1.0 + r(2, 2) - r(0, 0) - r(1, 1), 0.0));
    q << (r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, 0.25 * s;
  }
  if (q[0] < 0) q = -q;
  return q.normalized();
}

double quat_angle(const Vec4& a, const Vec4& b) {
  const double d = std::min(1.0, std::abs(a.dot(b)));
  return 2.0 * std::acos(d);
}

Vec4 quat_exp(const Vec3& theta) {
  const double a = theta.norm();
  if (a < 1e-8) return Vec4(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z()).normalized();
  const double k = std::sin(0.5 * a) / a;
  return Vec4(std::cos(0.5 * a), k * theta.x(), k * theta.y(), k * theta.z());
}

Vec3 quat_log(const Vec4& q_in) {
  // fold the double cover: q and -q are the same rotation
  const Vec4 q = q_in[0] < 0 ? Vec4(-q_in) : q_in;
  const Vec3 v = q.tail<3>();
  const double vn = v.norm();
  if (vn < 1e-12) return 2.0 * v / q[0];
  return (2.0 * std::atan2(vn, q[0]) / vn) * v;
}

}  // namespace cablesim
