#include "sim/run_observers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

void SummaryWriter::on_end(const RunSummary& r) { write_file_atomic(path_.string(), summary_json(r)); }

}  // namespace cablesim::sim
