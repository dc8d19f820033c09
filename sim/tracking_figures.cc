#include "sim/tracking_figures.h"

#include <algorithm>
#include <cmath>

namespace cablesim::sim {

namespace {
constexpr double kRadToDeg = 57.29577951308232;
constexpr double kSampleRate = 50;  // Hz, of the positions kept for the lag
constexpr double kMaxLag = 1.0, kLagStep = 0.002;  // s
}  // namespace

TrackingFigures::TrackingFigures(const scenario::Scenario& s) : ref_(s.reference), every_(1.0 / kSampleRate) {
  const size_t n = static_cast<size_t>(s.duration * kSampleRate) + 2;
  t_.reserve(n);
  p_.reserve(n);
}

void TrackingFigures::add(double t, double position_error, double attitude_error, const Vec3& p) {
  if (t >= ref_.end_time()) {
    ++after_steps_;
    after_max_ = std::max(after_max_, position_error);
    return;
  }
  if (!ref_.moves(t, t)) return;
  ++moving_steps_;
  pos_sq_ += position_error * position_error;
  att_sq_ += attitude_error * attitude_error;
  pos_max_ = std::max(pos_max_, position_error);
  att_max_ = std::max(att_max_, attitude_error);
  if ((t_.empty() || t - t_.back() >= every_ - 1e-9) && t_.size() < t_.capacity()) {
    t_.push_back(t);
    p_.push_back(p);
  }
}

std::optional<MovingTracking> TrackingFigures::figures() const {
  if (moving_steps_ == 0) return std::nullopt;
  MovingTracking m;
  m.position_rms_m = std::sqrt(pos_sq_ / moving_steps_);
  m.position_max_m = pos_max_;
  m.attitude_rms_deg = std::sqrt(att_sq_ / moving_steps_) * kRadToDeg;
  m.attitude_max_deg = att_max_ * kRadToDeg;
  m.after_stop_position_max_m = after_steps_ > 0 ? after_max_ : std::nan("");
  // the lag tau >= 0 minimising the mean squared distance of p(t) to ref(t - tau)
  double best = -1;
  for (double tau = 0; tau <= kMaxLag + 1e-12; tau += kLagStep) {
    double sq = 0;
    for (size_t k = 0; k < t_.size(); ++k) sq += (p_[k] - ref_.at(t_[k] - tau).p).squaredNorm();
    if (best < 0 || sq < best) {
      best = sq;
      m.lag_s = tau;
    }
  }
  return m;
}

}  // namespace cablesim::sim
