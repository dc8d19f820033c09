// small rotation helpers shared by the inner loops, the NMPC and the bridge.
// conventions: quaternions are stored w, x, y, z (as in MuJoCo) and rotate
// vectors from the body (or load) frame to the world frame: v_world = R(q) v_body.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace cablesim {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

// skew-symmetric matrix: hat(a) b = a x b
inline Mat3 hat(const Vec3& a) {
  Mat3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

// inverse of hat on the skew part of m
inline Vec3 vee(const Mat3& m) { return Vec3(m(2, 1), m(0, 2), m(1, 0)); }

// rotation matrix of a unit quaternion (w, x, y, z), body to world
inline Mat3 quat_to_rot(const Vec4& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3 r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return r;
}

// unit quaternion (w >= 0) of a rotation matrix (Shepperd's method)
Vec4 rot_to_quat(const Mat3& r);

// left multiplication matrix: a (x) b = quat_left(a) b
inline Mat4 quat_left(const Vec4& a) {
  Mat4 m;
  m << a[0], -a[1], -a[2], -a[3], a[1], a[0], -a[3], a[2], a[2], a[3], a[0],
      -a[1], a[3], -a[2], a[1], a[0];
  return m;
}

// right multiplication matrix: a (x) b = quat_right(b) a
inline Mat4 quat_right(const Vec4& b) {
  Mat4 m;
  m << b[0], -b[1], -b[2], -b[3], b[1], b[0], b[3], -b[2], b[2], -b[3], b[0],
      b[1], b[3], b[2], -b[1], b[0];
  return m;
}

inline Vec4 quat_mul(const Vec4& a, const Vec4& b) { return quat_left(a) * b; }
inline Vec4 quat_conj(const Vec4& q) { return Vec4(q[0], -q[1], -q[2], -q[3]); }

// rotation angle in radians between two unit quaternions, in [0, pi]
double quat_angle(const Vec4& a, const Vec4& b);

// quaternion of the rotation vector theta (rad)
Vec4 quat_exp(const Vec3& theta);
// rotation vector of the unit quaternion q, angle in [0, pi] (double cover folded)
Vec3 quat_log(const Vec4& q);

}  // namespace cablesim
