// shared helpers of the NMPC tests: random models and states, the paper's
// 4-UAV problem.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "controller/nmpc/layout.h"
#include "controller/nmpc/params.h"

namespace cablesim::nmpc::test {

inline Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}

// n cables with random attach points, lengths and masses, random SPD inertia
inline ModelParams random_model(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ModelParams m;
  m.load_mass = 2.0 + 3.0 * std::abs(u(rng));
  Mat3 a;
  for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = u(rng);
  m.load_inertia = 0.3 * a * a.transpose() + 0.5 * Mat3::Identity();
  for (int i = 0; i < n; ++i) {
    m.attach.push_back(Vec3(u(rng), u(rng), 0.3 * u(rng)));
    m.cable_length.push_back(2.5 + 1.5 * u(rng));
    m.uav_mass.push_back(1.0 + 0.5 * u(rng));
  }
  return m;
}

// random state with unit q and s_i (cables roughly hanging) and a random input
inline void random_point(int n, std::mt19937& rng, Eigen::VectorXd& x, Eigen::VectorXd& u) {
  using namespace layout;
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  x.resize(nx(n));
  u.resize(nu(n));
  for (int i = 0; i < x.size(); ++i) x[i] = d(rng);
  std::normal_distribution<double> g(0.0, 1.0);
  x.segment<4>(kQ) = Vec4(g(rng), g(rng), g(rng), g(rng)).normalized();
  for (int i = 0; i < n; ++i) {
    x.segment<3>(s(i)) = (random_unit(rng) + Vec3(0, 0, -1.5)).normalized();
    u.segment<3>(c(i)) = 2.0 * Vec3(d(rng), d(rng), d(rng));
    u[t(i)] = 12.0 + 6.0 * d(rng);
  }
}

// the paper's 4-UAV problem: 4 kg load, four 1 kg UAVs on 4 m cables attached
// at 1 m from the CoM every 90 deg (45, 135, 225, 315 deg)
inline NmpcParams paper_params() {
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

// n UAVs on 4 m cables evenly spread on a circle around the CoM, 1 kg of load
// per UAV. the radius keeps neighbouring vertical cables 1.3 m apart (at least
// 1 m radius), so the rest state respects the 1 m UAV-cable distance; the
// inertia is the paper's load scaled with mass and radius^2.
inline NmpcParams ring_params(int n) {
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

// load at rest at the origin with identity attitude and vertical cables
inline Eigen::VectorXd rest_state(int n) {
  using namespace layout;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nx(n));
  x[kQ] = 1.0;
  for (int i = 0; i < n; ++i) x.segment<3>(s(i)) = Vec3(0, 0, -1);
  return x;
}

}  // namespace cablesim::nmpc::test
