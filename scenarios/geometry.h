// small geometry of the scenario's plain arrays (no Eigen in the format layer's
// headers): norms and rotations by a unit quaternion [w, x, y, z].
#pragma once

#include <cmath>

#include "scenarios/scenario.h"

namespace cablesim::scenario {

inline double norm3(const Arr3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// R(q) v: from the rotated (load) frame to the world
inline Arr3 rotate(const Arr4& q, const Arr3& v) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {(1 - 2 * (y * y + z * z)) * v[0] + 2 * (x * y - w * z) * v[1] + 2 * (x * z + w * y) * v[2],
          2 * (x * y + w * z) * v[0] + (1 - 2 * (x * x + z * z)) * v[1] + 2 * (y * z - w * x) * v[2],
          2 * (x * z - w * y) * v[0] + 2 * (y * z + w * x) * v[1] + (1 - 2 * (x * x + y * y)) * v[2]};
}

// R(q)^T v
inline Arr3 rotate_inverse(const Arr4& q, const Arr3& v) { return rotate({q[0], -q[1], -q[2], -q[3]}, v); }

}  // namespace cablesim::scenario
