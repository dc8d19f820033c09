#include "disturbances/wind.h"

#include <cmath>

namespace cablesim::disturbances {

namespace {
constexpr double kPi = 3.14159265358979323846;
Vec3 vec(const scenario::Arr3& a) { return Vec3(a[0], a[1], a[2]); }
}  // namespace

Vec3 gust_wind(const scenario::Gust& g, double t) {
  const double tau = t - g.start;
  if (tau <= 0 || tau >= g.duration) return Vec3::Zero();
  return 0.5 * (1 - std::cos(2 * kPi * tau / g.duration)) * vec(g.amplitude);
}

Wind::Wind(const scenario::AeroDisturbances& spec, unsigned seed, double timestep)
    : spec_(spec),
      wind_(vec(spec.wind)),
      varies_(!spec.gusts.empty() || spec.turbulence.enabled),
      rng_(seed, stream::turbulence) {
  if (spec.turbulence.enabled) {
    const auto& tb = spec.turbulence;
    for (int k = 0; k < 3; ++k) {
      const double a = std::exp(-timestep * tb.airspeed / tb.length_scale[k]);
      a_[k] = a;
      b_[k] = tb.intensity[k] * std::sqrt(1 - a * a);
    }
  }
}

const Vec3& Wind::step(double t) {
  if (spec_.turbulence.enabled) {
    // the first sample from the stationary distribution, then one step each
    for (int k = 0; k < 3; ++k) {
      const double n = rng_.normal();
      turb_[k] = started_ ? a_[k] * turb_[k] + b_[k] * n : spec_.turbulence.intensity[k] * n;
    }
    started_ = true;
  }
  wind_ = vec(spec_.wind) + turb_;
  for (const auto& g : spec_.gusts) wind_ += gust_wind(g, t);
  return wind_;
}

}  // namespace cablesim::disturbances
