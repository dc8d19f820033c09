// tracking figures of a moving reference, on the simulated truth: RMS and
// largest position and attitude error while the reference moves, the time lag
// that best aligns the load's path with the reference, and the largest error
// after the reference stopped for good. samples are stored at construction
// size (allocation-free while running); the lag is searched at the end.
#pragma once

#include <optional>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/reference.h"
#include "sim/run_summary.h"

namespace cablesim::sim {

class TrackingFigures {
 public:
  explicit TrackingFigures(const scenario::Scenario& s);
  // one physics step at time t (s): the errors to the reference (m, rad) and
  // the load's CoM position (m, world)
  void add(double t, double position_error, double attitude_error, const Vec3& p);
  // none when the reference never moved during the run
  std::optional<MovingTracking> figures() const;

 private:
  ReferenceTrajectory ref_;
  double every_;  // s between the stored positions
  long moving_steps_ = 0, after_steps_ = 0;
  double pos_sq_ = 0, att_sq_ = 0, pos_max_ = 0, att_max_ = 0, after_max_ = 0;
  std::vector<double> t_;
  std::vector<Vec3> p_;
};

}  // namespace cablesim::sim
