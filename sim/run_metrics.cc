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

std::array<double, kLimits> margins(const bridge::Truth& t, const scenario::ConstraintsSpec& c) {
  std::array<double, kLimits> m;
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
      slack_run_(s.uavs.size(), 0),
      moving_(s) {
  for (int k = 0; k < 4; ++k) pos_err_[k] = att_err_[k] = std::nan("");
  time_to_20pct_ = std::nan("");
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
  if (std::isnan(time_to_20pct_) && pos_err_[3] <= 0.2 * pos_err_[0] && att_err_[3] <= 0.2 * att_err_[0]) {
    time_to_20pct_ = t;
  }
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

TrackingSummary RunMetrics::tracking() const {
  TrackingSummary t;
  t.position_error_m = {pos_err_[0], pos_err_[1], pos_err_[2], pos_err_[3]};
  t.attitude_error_deg = {att_err_[0], att_err_[1], att_err_[2], att_err_[3]};
  t.max_speed_horizontal = vh_max_;
  t.max_speed_vertical = vv_max_;
  t.time_to_20pct_s = time_to_20pct_;
  t.moving = moving_.figures();
  return t;
}

ConstraintSummary RunMetrics::constraints() const {
  ConstraintSummary c;
  c.tension_min_N = t_min_;
  c.tension_max_N = t_max_;
  c.thrust_min_N = f_min_;
  c.thrust_max_N = f_max_;
  c.s_z_max = sz_max_;
  c.sigma_max_N = sigma_max_;
  c.distance_min_m = d_min_;
  c.violation_fraction = steps_ ? static_cast<double>(violating_steps_) / steps_ : 0.0;
  c.slack_events = slack_events_;
  c.slack_time_s = slack_steps_ * dt_;
  c.slack_longest_s = slack_longest_ * dt_;
  c.slack_depth_max_m = slack_depth_max_;
  c.margin_min = margin_min_;
  c.violated = violated_;
  return c;
}

NmpcSummary RunMetrics::nmpc() const {
  NmpcSummary n;
  n.time_median_ms = percentile(solve_ms_, 0.5);
  n.time_p99_ms = percentile(solve_ms_, 0.99);
  n.time_max_ms = solve_ms_.empty() ? std::nan("") : *std::max_element(solve_ms_.begin(), solve_ms_.end());
  n.status_counts = status_counts_;
  n.fallbacks = fallbacks_;
  return n;
}

void RunMetrics::on_start(const RunContext& c) {
  loop_ = c.loop;
  if (!loop_) return;
  // every step the run can make: one at the start, then one per period
  const double rate = loop_->controller().rate();
  step_cpu_ms_.reserve(static_cast<size_t>(s_.duration * rate) + 2);
}

ControllerSummary RunMetrics::controller() const {
  ControllerSummary c;
  if (loop_) c.name = loop_->controller().name();
  c.steps = static_cast<long>(step_cpu_ms_.size());
  c.step_cpu_median_ms = percentile(step_cpu_ms_, 0.5);
  c.step_cpu_p99_ms = percentile(step_cpu_ms_, 0.99);
  c.step_cpu_max_ms = step_cpu_ms_.empty() ? std::nan("") : *std::max_element(step_cpu_ms_.begin(), step_cpu_ms_.end());
  return c;
}

void RunMetrics::report(RunSummary& r) const {
  r.controller = controller();
  r.tracking = tracking();
  r.constraints = constraints();
  r.nmpc = nmpc();
  r.nmpc_solves = solves();
  r.nmpc_failures = failed_solves();
}

}  // namespace cablesim::sim
