#include "sim/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cablesim::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

}  // namespace

const char* limit_name(Limit l) {
  static const char* names[] = {"tension", "thrust", "s_z", "sigma", "distance"};
  return names[static_cast<int>(l)];
}

std::array<double, static_cast<int>(Limit::count)> margins(const bridge::Truth& t,
                                                           const scenario::ConstraintsSpec& c) {
  std::array<double, static_cast<int>(Limit::count)> m;
  m.fill(kInf);
  auto lower = [](double x, double lo) { return (x - lo) / std::abs(lo); };
  auto upper = [](double x, double hi) { return (hi - x) / std::abs(hi); };
  for (size_t i = 0; i < t.tension.size(); ++i) {
    auto& mt = m[static_cast<int>(Limit::tension)];
    if (c.tension.enabled) mt = std::min({mt, lower(t.tension[i], c.tension.min), upper(t.tension[i], c.tension.max)});
    auto& mf = m[static_cast<int>(Limit::thrust)];
    if (c.thrust.enabled) mf = std::min({mf, lower(t.thrust[i], c.thrust.min), upper(t.thrust[i], c.thrust.max)});
    auto& ms = m[static_cast<int>(Limit::s_z)];
    if (c.s_z_max.enabled) ms = std::min(ms, upper(t.s_z[i], c.s_z_max.value));
    auto& mg = m[static_cast<int>(Limit::sigma)];
    if (c.sigma_max.enabled) mg = std::min(mg, upper(t.sigma[i], c.sigma_max.value));
  }
  if (c.min_distance.enabled && t.tension.size() > 1) {
    m[static_cast<int>(Limit::distance)] = lower(t.distance_min, c.min_distance.value);
  }
  return m;
}

RunMetrics::RunMetrics(const scenario::Scenario& s)
    : s_(s),
      dt_(s.physics.timestep),
      t_min_(kInf), t_max_(-kInf), f_min_(kInf), f_max_(-kInf), sz_max_(-kInf), sigma_max_(-kInf), d_min_(kInf),
      margin_min_(kInf),
      was_slack_(s.uavs.size(), false),
      slack_run_(s.uavs.size(), 0) {
  for (int k = 0; k < 4; ++k) pos_err_[k] = att_err_[k] = std::nan("");
  solve_ms_.reserve(static_cast<size_t>(s.duration * s.nmpc.rate) + 2);
}

void RunMetrics::add(double t, const bridge::Truth& truth, const Vec3& v) {
  if (steps_ == 0) {
    pos_err_[0] = truth.position_error;
    att_err_[0] = truth.attitude_error * kRadToDeg;
  }
  // the first step at or after 5 s and 10 s
  if (!have_t5_ && t >= 5.0 - 1e-9) {
    pos_err_[1] = truth.position_error;
    att_err_[1] = truth.attitude_error * kRadToDeg;
    have_t5_ = true;
  }
  if (!have_t10_ && t >= 10.0 - 1e-9) {
    pos_err_[2] = truth.position_error;
    att_err_[2] = truth.attitude_error * kRadToDeg;
    have_t10_ = true;
  }
  pos_err_[3] = truth.position_error;
  att_err_[3] = truth.attitude_error * kRadToDeg;
  vh_max_ = std::max(vh_max_, std::hypot(v.x(), v.y()));
  vv_max_ = std::max(vv_max_, std::abs(v.z()));
  bool any_slack = false;
  for (size_t i = 0; i < truth.tension.size(); ++i) {
    t_min_ = std::min(t_min_, truth.tension[i]);
    t_max_ = std::max(t_max_, truth.tension[i]);
    f_min_ = std::min(f_min_, truth.thrust[i]);
    f_max_ = std::max(f_max_, truth.thrust[i]);
    sz_max_ = std::max(sz_max_, truth.s_z[i]);
    sigma_max_ = std::max(sigma_max_, truth.sigma[i]);
    if (truth.slack[i] && !was_slack_[i]) ++slack_events_;
    was_slack_[i] = truth.slack[i];
    any_slack |= truth.slack[i];
    // how long and how loose: a dropout of the tension alone leaves the span at the length
    slack_run_[i] = truth.slack[i] ? slack_run_[i] + 1 : 0;
    slack_longest_ = std::max(slack_longest_, slack_run_[i]);
    if (truth.slack[i]) slack_depth_max_ = std::max(slack_depth_max_, s_.uavs[i].cable_length - truth.span[i]);
  }
  if (any_slack) ++slack_steps_;
  d_min_ = std::min(d_min_, truth.distance_min);
  const auto m = margins(truth, s_.limits);
  last_margin_ = *std::min_element(m.begin(), m.end());
  margin_min_ = std::min(margin_min_, last_margin_);
  bool violating = false;
  for (size_t k = 0; k < m.size(); ++k) {
    if (m[k] < 0) {
      violated_[k] = true;
      violating = true;
    }
  }
  if (violating) ++violating_steps_;
  ++steps_;
}

void RunMetrics::add_solve(const nmpc::SolveStats& st) {
  solve_ms_.push_back(1e3 * (st.prepare_time_s + st.feedback_time_s));
  ++status_counts_[static_cast<int>(st.status)];
  if (st.fallback != nmpc::Fallback::none) ++fallbacks_;
}

void RunMetrics::write(Json& j) const {
  j.begin("tracking");
  j.begin("position_error_m").num("initial", pos_err_[0]).num("t5", pos_err_[1]).num("t10", pos_err_[2]).num("final", pos_err_[3]).end();
  j.begin("attitude_error_deg").num("initial", att_err_[0]).num("t5", att_err_[1]).num("t10", att_err_[2]).num("final", att_err_[3]).end();
  j.num("max_speed_horizontal", vh_max_).num("max_speed_vertical", vv_max_).end();
  j.begin("constraints");
  j.num("tension_min_N", t_min_).num("tension_max_N", t_max_).num("thrust_min_N", f_min_).num("thrust_max_N", f_max_);
  j.num("s_z_max", sz_max_).num("sigma_max_N", sigma_max_).num("distance_min_m", d_min_);
  j.num("violation_fraction", steps_ ? static_cast<double>(violating_steps_) / steps_ : 0.0);
  j.num("slack_events", slack_events_).num("slack_time_s", slack_steps_ * dt_);
  j.num("slack_longest_s", slack_longest_ * dt_).num("slack_depth_max_m", slack_depth_max_);
  j.num("margin_min", margin_min_);
  j.begin("violated");
  for (int k = 0; k < static_cast<int>(Limit::count); ++k) j.boolean(limit_name(static_cast<Limit>(k)), violated_[k]);
  j.end().end();
  j.begin("nmpc").num("solves", static_cast<double>(solve_ms_.size()));
  j.begin("time_ms").num("median", percentile(solve_ms_, 0.5)).num("p99", percentile(solve_ms_, 0.99));
  j.num("max", solve_ms_.empty() ? std::nan("") : *std::max_element(solve_ms_.begin(), solve_ms_.end())).end();
  j.begin("status_counts");
  for (int k = 0; k < static_cast<int>(status_counts_.size()); ++k) {
    if (status_counts_[k]) j.num(nmpc::to_string(static_cast<nmpc::SolveStatus>(k)), status_counts_[k]);
  }
  j.end().num("fallbacks", fallbacks_).end();
}

}  // namespace cablesim::sim
