// the typed measured state: every field at its place of the ambient layout,
// and pack / unpack inverse to each other.
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "controller/nmpc/layout.h"
#include "controller/nmpc/measured_state.h"
#include "controller/nmpc/paper_problem.h"

using namespace cablesim;
using namespace cablesim::nmpc;
using namespace cablesim::nmpc::layout;
using Eigen::VectorXd;

namespace {

// a state whose every entry is distinct
MeasuredState numbered(int n) {
  MeasuredState m(n);
  m.p = Vec3(1, 2, 3);
  m.v = Vec3(4, 5, 6);
  m.q = Vec4(7, 8, 9, 10);
  m.omega = Vec3(11, 12, 13);
  for (int i = 0; i < n; ++i) {
    const double b = 100.0 * (i + 1);
    m.cables[i].s = Vec3(b + 1, b + 2, b + 3);
    m.cables[i].r = Vec3(b + 4, b + 5, b + 6);
    m.cables[i].rdot = Vec3(b + 7, b + 8, b + 9);
  }
  return m;
}

}  // namespace

TEST(MeasuredState, PacksEveryFieldAtItsLayoutIndex) {
  const int n = 3;
  const MeasuredState m = numbered(n);
  VectorXd x = VectorXd::Constant(nx(n), -1.0);
  m.pack(x);
  EXPECT_EQ(x.segment<3>(kP), m.p);
  EXPECT_EQ(x.segment<3>(kV), m.v);
  EXPECT_EQ(x.segment<4>(kQ), m.q);
  EXPECT_EQ(x.segment<3>(kW), m.omega);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(x.segment<3>(s(i)), m.cables[i].s) << i;
    EXPECT_EQ(x.segment<3>(r(i)), m.cables[i].r) << i;
    EXPECT_EQ(x.segment<3>(rdot(i)), m.cables[i].rdot) << i;
  }
  // every entry written
  EXPECT_GT(x.minCoeff(), 0.0);
}

TEST(MeasuredState, UnpackInvertsPack) {
  const int n = 4;
  const MeasuredState m = numbered(n);
  VectorXd x(nx(n));
  m.pack(x);
  MeasuredState back(n);
  back.unpack(x);
  VectorXd y = VectorXd::Zero(nx(n));
  back.pack(y);
  EXPECT_EQ(x, y);
  EXPECT_EQ(back.q, m.q);
  EXPECT_EQ(back.cables[n - 1].rdot, m.cables[n - 1].rdot);
}

TEST(MeasuredState, DefaultIsTheLoadAtRest) {
  const MeasuredState m(2);
  VectorXd x = VectorXd::Constant(nx(2), 5.0);
  m.pack(x);
  EXPECT_EQ(x, rest_state(2));
}
