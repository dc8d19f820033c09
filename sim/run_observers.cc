#include "sim/run_observers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scenarios/keys.h"
#include "sim/closed_loop.h"
#include "sim/json.h"

namespace cablesim::sim {

namespace {

void draw(double t, double total, bool done) {
  const int width = 40;
  const int filled = static_cast<int>(width * std::min(1.0, t / total));
  std::fprintf(stderr, "\r[%.*s%*s] %5.1f / %.1f s", filled, "########################################",
               width - filled, "", t, total);
  if (done) std::fputc('\n', stderr);
  std::fflush(stderr);
}

// median, p99 (nearest rank) and max of v (NaN without values)
Quantiles quantiles(std::vector<double> v) {
  if (v.empty()) return {std::nan(""), std::nan(""), std::nan("")};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<size_t>(std::max(0.0, std::ceil(q * v.size()) - 1)))];
  };
  return {at(0.5), at(0.99), v.back()};
}

}  // namespace

void ProgressBar::on_start(const RunContext& c) {
  total_ = c.scenario.duration;
  every_ = std::max(1L, std::lround(c.scenario.duration / c.scenario.physics.timestep) / 200);
}

void ProgressBar::on_step(const StepView& v) {
  if (v.k % every_ == 0) draw(v.d->time, total_, false);
}

void ProgressBar::on_end(const RunSummary& r) { draw(r.simulated_time, total_, true); }

void DisturbanceRecord::on_start(const RunContext& c) {
  s_ = &c.scenario;
  loop_ = c.loop;
}

void DisturbanceRecord::on_step(const StepView& v) {
  const double* w = v.m->opt.wind;
  const double speed = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  ++steps_;
  wind_speed_sum_ += speed;
  wind_speed_max_ = std::max(wind_speed_max_, speed);
  degraded_steps_ += v.degraded_rotors > 0;
}

void DisturbanceRecord::report(RunSummary& r) const {
  if (!s_->disturbances.any() && !s_->nmpc.model.any()) return;
  DisturbanceSummary d;
  d.nmpc_model_mismatch = s_->nmpc.model.any();
  d.wind_speed_mean = steps_ ? wind_speed_sum_ / steps_ : 0.0;
  d.wind_speed_max = wind_speed_max_;
  d.actuator_fault_time = degraded_steps_ * s_->physics.timestep;
  if (loop_ && !loop_->open_loop()) d.closed_loop = DisturbanceSummary::ClosedLoopFigures{loop_->sensors().delay(), loop_->skipped_updates()};
  r.disturbances = d;
}

void TimingRecord::on_start(const RunContext& c) {
  s_ = &c.scenario;
  loop_ = c.loop;
  if (!loop_) return;
  // every step the run can make: one at the start, then one per period
  const size_t steps = static_cast<size_t>(c.scenario.duration * loop_->controller().rate()) + 2;
  compute_ms_.reserve(steps);
  cpu_ms_.reserve(steps);
  model_ms_.reserve(steps);
}

void TimingRecord::on_step(const StepView&) {
  if (!loop_ || !loop_->stepped() || cpu_ms_.size() == cpu_ms_.capacity()) return;
  compute_ms_.push_back(1e3 * loop_->last_step_compute());
  cpu_ms_.push_back(1e3 * loop_->last_step_cost().cpu_s);
  model_ms_.push_back(1e3 * loop_->last_step_cost().model_s);
}

void TimingRecord::report(RunSummary& r) const {
  if (!loop_) return;
  TimingSummary t;
  t.mode = scenario::kTimingModes(s_->timing.mode);
  t.cpu_scale = s_->timing.cpu_scale;
  t.steps = loop_->timing().steps();
  t.overruns = loop_->timing().overruns();
  t.skipped_ticks = loop_->timing().skipped_ticks();
  t.effective_rate_hz = r.simulated_time > 0 ? t.steps / r.simulated_time : 0.0;
  t.compute_ms = quantiles(compute_ms_);
  t.cpu_ms = quantiles(cpu_ms_);
  t.model_ms = quantiles(model_ms_);
  r.timing = t;
}

void SummaryWriter::on_end(const RunSummary& r) { write_file_atomic(path_.string(), summary_json(r)); }

}  // namespace cablesim::sim
