// shared helpers of the NMPC tests: random models and states (the paper's
// problem is in controller/nmpc/paper_problem.h).
#pragma once

#include <Eigen/Core>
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

}  // namespace cablesim::nmpc::test
