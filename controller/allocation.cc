#include "controller/allocation.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cablesim::controller {

namespace {

// relative slack when comparing against the rotor limits
constexpr double kTol = 1e-9;

void require_positive(double v, const char* field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string(field) + " must be finite and > 0 (got " +
                                std::to_string(v) + ")");
}

}  // namespace

Mat4 mixing_matrix(double arm_length, double yaw_moment_coefficient) {
  Mat4 m;
  for (int k = 0; k < 4; ++k) {
    // rotor k at angle 45 deg + k 90 deg; diagonal rotors share a spin direction
    const double th = M_PI / 4 + k * M_PI / 2;
    const double x = arm_length * std::cos(th), y = arm_length * std::sin(th);
    const double kappa = (k % 2 == 0 ? -1.0 : 1.0) * yaw_moment_coefficient;
    m.col(k) << 1.0, y, -x, kappa;
  }
  return m;
}

RotorAllocator::RotorAllocator(double arm_length, double rotor_max_thrust,
                               double yaw_moment_coefficient)
    : fmax_(rotor_max_thrust) {
  require_positive(arm_length, "uav.arm_length");
  require_positive(rotor_max_thrust, "uav.rotor_max_thrust");
  require_positive(yaw_moment_coefficient, "uav.yaw_moment_coefficient");
  mix_ = mixing_matrix(arm_length, yaw_moment_coefficient);
  unmix_ = mix_.inverse();
}

Allocation RotorAllocator::allocate(double thrust, const Vec3& moment) const {
  Allocation out;
  // non-finite components are dropped (and reported)
  double f_req = thrust;
  Vec3 m_req = moment;
  if (!std::isfinite(f_req)) {
    f_req = 0.0;
    out.thrust_adjusted = true;
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(m_req[i])) {
      m_req[i] = 0.0;
      (i < 2 ? out.roll_pitch_reduced : out.yaw_reduced) = true;
    }
  }

  // per-rotor flags from the exact inverse
  const Vec4 exact = unmix_ * Vec4(f_req, m_req.x(), m_req.y(), m_req.z());
  const double tol = kTol * fmax_;
  for (int k = 0; k < 4; ++k) out.rotor_saturated[k] = exact[k] < -tol || exact[k] > fmax_ + tol;

  // 1. collective thrust within what four rotors can give
  double f = std::clamp(f_req, 0.0, 4.0 * fmax_);

  // per-rotor share of collective thrust (all 1/4 for the X layout), roll/pitch and yaw parts
  const Vec4 u = unmix_.col(0);
  Vec4 rp = unmix_.col(1) * m_req.x() + unmix_.col(2) * m_req.y();
  const Vec4 yaw = unmix_.col(3) * m_req.z();

  // 2. largest yaw share beta in [0, 1] with base + beta yaw inside the limits
  auto largest_yaw_share = [&](const Vec4& base, double& beta) {
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 4; ++k) {
      if (yaw[k] > 0.0) {
        lo = std::max(lo, -base[k] / yaw[k]);
        hi = std::min(hi, (fmax_ - base[k]) / yaw[k]);
      } else if (yaw[k] < 0.0) {
        lo = std::max(lo, (fmax_ - base[k]) / yaw[k]);
        hi = std::min(hi, -base[k] / yaw[k]);
      } else if (base[k] < -tol || base[k] > fmax_ + tol) {
        return false;
      }
    }
    beta = std::max(hi, 0.0);
    return lo <= hi + kTol;
  };
  double beta = 1.0;
  if (!largest_yaw_share(u * f + rp, beta)) {
    // 3. no yaw share works: keep roll/pitch, scaled only if it spans more than the
    // rotor range, and move the collective thrust the least to fit it
    const double spread = rp.maxCoeff() - rp.minCoeff();
    if (spread > fmax_ + tol) {
      rp *= fmax_ / spread;
      out.roll_pitch_reduced = true;
    }
    double f_lo = 0.0, f_hi = 4.0 * fmax_;
    for (int k = 0; k < 4; ++k) {
      f_lo = std::max(f_lo, -rp[k] / u[k]);
      f_hi = std::min(f_hi, (fmax_ - rp[k]) / u[k]);
    }
    f = std::clamp(f, f_lo, std::max(f_lo, f_hi));
    // beta = 0 fits now; take the largest share that still does
    largest_yaw_share(u * f + rp, beta);
  }
  if (std::abs(f - f_req) > tol) out.thrust_adjusted = true;
  if (beta < 1.0 - kTol) out.yaw_reduced = true;
  const Vec4 base = u * f + rp;

  // rotor thrusts (the clamp only removes rounding) and what they achieve
  out.rotor_thrust = (base + beta * yaw).cwiseMax(0.0).cwiseMin(fmax_);
  const Vec4 achieved = mix_ * out.rotor_thrust;
  out.thrust = achieved[0];
  out.moment = achieved.tail<3>();
  return out;
}

}  // namespace cablesim::controller
