#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "common/so3.h"

using namespace cablesim;

TEST(So3, HatVeeRoundTripAndCrossProduct) {
  const Vec3 a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((hat(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((vee(hat(a)) - a).norm(), 1e-15);
}

TEST(So3, QuaternionMatchesEigen) {
  Eigen::Quaterniond e = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.1).normalized();
  const Vec4 q(e.w(), e.x(), e.y(), e.z());
  EXPECT_LT((quat_to_rot(q) - e.toRotationMatrix()).norm(), 1e-14);
  const Vec4 back = rot_to_quat(quat_to_rot(q));
  EXPECT_LT((back - q).norm(), 1e-12);
  // all four branches of the matrix-to-quaternion conversion
  for (const Vec4& t : {Vec4(0.01, 1, 0.2, 0.1), Vec4(0.01, 0.1, 1, 0.2), Vec4(0.01, 0.1, 0.2, 1)}) {
    const Vec4 u = t.normalized();
    EXPECT_LT((rot_to_quat(quat_to_rot(u)) - u).norm(), 1e-12);
  }
}

TEST(So3, ProductMatricesAgree) {
  const Vec4 a = Vec4(0.2, 0.4, -0.1, 0.9).normalized(), b = Vec4(-0.6, 0.1, 0.5, 0.3).normalized();
  EXPECT_LT((quat_left(a) * b - quat_right(b) * a).norm(), 1e-15);
  EXPECT_LT((quat_to_rot(quat_mul(a, b)) - quat_to_rot(a) * quat_to_rot(b)).norm(), 1e-14);
  EXPECT_NEAR(quat_angle(a, a), 0.0, 1e-7);
  EXPECT_NEAR(quat_angle(a, -a), 0.0, 1e-7);  // antipodal quaternions are the same rotation
  const Vec4 yaw90(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
  EXPECT_NEAR(quat_angle(Vec4(1, 0, 0, 0), yaw90), M_PI / 2, 1e-12);
}
