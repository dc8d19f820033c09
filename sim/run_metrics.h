// statistics of a run on the simulated truth, accumulated every physics step,
// and of its NMPC solves: the summary's tracking, constraint and NMPC figures.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "bridge/metrics.h"
#include "controller/nmpc/nmpc.h"
#include "scenarios/scenario.h"
#include "sim/run_observer.h"
#include "sim/run_summary.h"
#include "sim/tracking_figures.h"

namespace cablesim::sim {

// normalised margins of one instant (>= 0 satisfied, < 0 violated), per limit
// the smallest over cables, UAVs and pairs:
//   tension (t - t_min)/t_min and (t_max - t)/t_max, thrust likewise,
//   s_z (s_z_max - s_z)/|s_z_max|, sigma (sigma_max - sigma)/|sigma_max|,
//   distance (d - d_min)/d_min. a disabled constraint has margin +inf.
std::array<double, kLimits> margins(const bridge::Truth& t, const scenario::ConstraintsSpec& c);

// as an observer: every step's truth, every solve, and the summary's
// tracking, constraints, nmpc and solve counts
class RunMetrics : public RunObserver {
 public:
  explicit RunMetrics(const scenario::Scenario& s);
  // one physics step at time t (s): truth and the load's CoM velocity (m/s, world)
  void add(double t, const bridge::Truth& truth, const Vec3& load_velocity);
  // one NMPC solve (its wall times of prepare and feedback)
  void add_solve(const nmpc::SolveStats& st);
  TrackingSummary tracking() const;
  ConstraintSummary constraints() const;
  NmpcSummary nmpc() const;

  void on_step(const StepView& v) override {
    add(v.d->time, *v.truth, v.truth_meas->load.v);
    if (loop_ && loop_->stepped() && step_cpu_ms_.size() < step_cpu_ms_.capacity()) {
      step_cpu_ms_.push_back(1e3 * loop_->last_step_cost().cpu_s);
    }
    moving_.add(v.d->time, v.truth->position_error, v.truth->attitude_error, v.truth_meas->load.p);
  }
  void on_solve(const SolveRecord& r) override { add_solve(r.stats); }
  void on_start(const RunContext& c) override;
  void report(RunSummary& r) const override;
  ControllerSummary controller() const;

  // the smallest margin of the last step (for the log)
  double last_margin() const { return last_margin_; }
  // NMPC solves so far, and those whose status was not success
  long solves() const { return static_cast<long>(solve_ms_.size()); }
  long failed_solves() const { return solves() - status_counts_[static_cast<int>(nmpc::SolveStatus::success)]; }

 private:
  const scenario::Scenario& s_;
  long steps_ = 0, violating_steps_ = 0;
  double dt_;
  double pos_err_[4], att_err_[4];  // initial, t5, t10, final
  bool have_t5_ = false, have_t10_ = false;
  double time_to_20pct_;  // s, NaN until reached
  double vh_max_ = 0, vv_max_ = 0;
  double t_min_, t_max_, f_min_, f_max_, sz_max_, sigma_max_, d_min_;
  double margin_min_, last_margin_ = 0;
  std::array<bool, kLimits> violated_{};
  std::vector<bool> was_slack_;
  long slack_events_ = 0, slack_steps_ = 0;
  // per cable: steps of its current slack interval; over the run: the longest
  // interval (steps) and how much shorter than its length a slack cable's span got (m)
  std::vector<long> slack_run_;
  long slack_longest_ = 0;
  double slack_depth_max_ = 0;
  std::vector<double> solve_ms_;
  // the controller's steps: their measured CPU time (ms)
  const ClosedLoop* loop_ = nullptr;
  std::vector<double> step_cpu_ms_;
  std::array<long, 5> status_counts_{};  // by nmpc::SolveStatus
  long fallbacks_ = 0;
  TrackingFigures moving_;
};

}  // namespace cablesim::sim
