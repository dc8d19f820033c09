#include "sim/compute_timing.h"

#include <time.h>

#include <algorithm>

namespace cablesim::sim {

namespace {
// s: two instants this close are the same tick (sums of periods round)
constexpr double kEps = 1e-9;
}  // namespace

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

ComputeTiming::ComputeTiming(const scenario::TimingSpec& spec, double period)
    : mode_(spec.mode), scale_(spec.cpu_scale), period_(period) {}

double ComputeTiming::cost(double cpu_s, double model_s) const {
  switch (mode_) {
    case scenario::TimingMode::ideal: return 0.0;
    case scenario::TimingMode::measured: return scale_ * cpu_s;
    case scenario::TimingMode::modelled: return scale_ * model_s;
  }
  return 0.0;
}

bool ComputeTiming::due(double t) {
  const bool ok = t > last_tick_ + kEps && t + kEps >= free_at_ + next_prepare_;
  if (!ok) ++skipped_;
  return ok;
}

void ComputeTiming::prepared(double t, double cost_s) {
  pending_ = true;
  // the period's work on one core: the last feedback and this preparation
  if (steps_ > 0 && last_feedback_ + cost_s > period_ + kEps) ++overruns_;
  prepared_at_ = t;
  prepare_cost_ = cost_s;
  // as late as it can to end at t, not before the processor is free
  start_ = std::max(free_at_, t - cost_s);
}

bool ComputeTiming::ready(double t) {
  const bool ok = start_ + prepare_cost_ <= t + kEps;
  if (!ok) ++skipped_;
  return ok;
}

double ComputeTiming::fed_back(double t, double cost_s, double next_prepare_max) {
  pending_ = false;
  ++steps_;
  last_feedback_ = cost_s;
  next_prepare_ = std::min(prepare_cost_, std::max(0.0, next_prepare_max));
  last_tick_ = t;
  free_at_ = t + cost_s;
  return free_at_;
}

}  // namespace cablesim::sim
