// the run's time series, each written by one observer that owns its columns
// (csv_log.h: the header and the rows come from one row description). every
// row is written whole as it is made; the first failed write ends the run.
#pragma once

#include <memory>

#include "sim/csv_log.h"
#include "sim/run_metrics.h"
#include "sim/run_observer.h"

namespace cablesim::sim {

// an observer writing one CSV file: its failure and its closing
class CsvObserver : public RunObserver {
 public:
  const OutputFile* failed_file() const override { return log_ && log_->failed() ? &log_->file() : nullptr; }
  void on_close() override {
    if (log_) log_->close();
  }

 protected:
  std::unique_ptr<CsvLog> log_;
};

// log.csv at the log rate: time (s); per body but the world its position (m),
// attitude (w x y z), linear and angular velocity (m/s, rad/s; world frame);
// per cable its length (m) and tension (N); every rotor's force (N); the
// reference pose; per UAV its thrust (N), s_z and sigma (N); the distances (m)
// of every UAV to every other's cable and their minimum; the position (m) and
// attitude (deg) errors; the smallest constraint margin (the metrics' of the
// step); the wind (m/s, world) of MuJoCo's fluid forces
class LogCsv : public CsvObserver {
 public:
  explicit LogCsv(const RunMetrics& metrics) : metrics_(metrics) {}
  void on_start(const RunContext& c) override;
  void on_log(const StepView& v) override;

 private:
  template <class Out>
  void describe(const StepView& v, Out& out) const;
  const RunMetrics& metrics_;
  const models::ModelIndex* ix_ = nullptr;
};

// qpos.csv at the log rate: time (s) and MuJoCo's generalised positions
class QposCsv : public CsvObserver {
 public:
  void on_start(const RunContext& c) override;
  void on_log(const StepView& v) override;

 private:
  template <class Out>
  void describe(const mjData* d, Out& out) const;
  int nq_ = 0;
};

// nmpc.csv, a row per NMPC solve: measurement and application times (s), the
// status and fallback (enum values), iterations, KKT residual, constraint
// violation, cost, wall times of prepare, feedback and the QP (ms), the step
// length and whether the QP was restarted; on the simulated clock (timing)
// the start of the step's preparation and the end of its feedback (s) and
// its computation (ms), then its thread CPU time and modelled cost (ms)
class NmpcCsv : public CsvObserver {
 public:
  void on_start(const RunContext& c) override;
  void on_solve(const SolveRecord& r) override;

 private:
  template <class Out>
  static void describe(const SolveRecord& r, Out& out);
};

// prediction.csv, the predicted paths of every NMPC solve at the log rate (the
// first solve and every solves-per-log-period after it): per horizon node the
// solve's time (s), the node, the load's position and every UAV's reference
// position (m, world)
class PredictionCsv : public CsvObserver {
 public:
  void on_start(const RunContext& c) override;
  void on_solve(const SolveRecord& r) override;

 private:
  template <class Out>
  void describe(double t, int node, Out& out) const;
  const ClosedLoop* loop_ = nullptr;
  int n_uavs_ = 0;
  long every_ = 1, solves_ = 0;
};

}  // namespace cablesim::sim
