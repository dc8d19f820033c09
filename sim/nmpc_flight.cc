#include "sim/nmpc_flight.h"

#include <algorithm>

#include "controller/nmpc/layout.h"
#include "sim/adapters.h"
#include "sim/horizon_reference.h"

namespace cablesim::sim {

NmpcFlight::NmpcFlight(const scenario::Scenario& s)
    : s_(s),
      nmpc_(std::make_unique<nmpc::Nmpc>(nmpc_params(s))),
      nref_(nmpc_->params()),
      consistent_(nmpc_->params().model, rest_forces(s)),
      measured_(static_cast<int>(s.uavs.size())),
      x_(Eigen::VectorXd::Zero(nmpc::layout::nx(static_cast<int>(s.uavs.size())))),
      cost_model_(nmpc::StepCostModel::calibrated(static_cast<int>(s.uavs.size()), s.nmpc.nodes)) {
  for (size_t i = 0; i < s.uavs.size(); ++i) nref_.heading[i] = s.uavs[i].heading;
}

CommandMode NmpcFlight::mode() const {
  return s_.inner_loop.mode == scenario::InnerLoopMode::position ? CommandMode::position : CommandMode::attitude;
}

void NmpcFlight::fill_state(const bridge::Measurement& meas, Eigen::VectorXd& x) {
  nmpc::MeasuredState& m = measured_;
  m.p = meas.load.p;
  m.v = meas.load.v;
  m.q = meas.load.q;
  m.omega = meas.load.omega;
  for (size_t i = 0; i < meas.cables.size(); ++i) {
    m.cables[i].s = meas.cables[i].s;
    m.cables[i].r = meas.cables[i].r;
    m.cables[i].rdot = meas.cables[i].r_dot;
  }
  m.pack(x);
}

void NmpcFlight::update_target_shift(const ControlInput& in) {
  const scenario::IntegralAction& ia = s_.nmpc.integral;
  if (ia.gain <= 0) return;
  // integrate near the reference only, then cap the shift (holding the integral there)
  const Vec3 e = in.reference->at(in.t).p - in.meas->load.p;
  if (e.norm() < ia.radius) error_integral_ += in.since * e;
  target_shift_ = ia.gain * error_integral_;
  const double n = target_shift_.norm();
  if (n > ia.limit) {
    target_shift_ *= ia.limit / n;
    error_integral_ = target_shift_ / ia.gain;
  }
}

void NmpcFlight::fill_reference(const ReferenceTrajectory& ref, double t) {
  const double h = nmpc_->dt(), e = kDifferenceStep;
  const int N = nmpc_->nodes();
  // shifted by the integral action
  if (!ref.moves(t - 2 * e, t + N * h + 2 * e)) {
    for (int k = 0; k <= N; ++k) {
      const PoseRef pr = ref.at(t + k * h);
      nref_.set_pose(k, pr.p + target_shift_, pr.q);
    }
    for (int k = 0; k < N; ++k) nref_.set_tensions(k, ref.tension());
    return;
  }
  consistent_horizon(ref, consistent_, t, h, target_shift_, nref_);
}

StepCost NmpcFlight::prepare(const ControlInput& in) {
  const double cpu0 = thread_cpu_seconds();
  if (!in.first) update_target_shift(in);
  fill_reference(*in.reference, in.t);
  // real-time iteration: shift the previous solution by the control periods
  // since it was made, linearise (before the measurement)
  if (!in.first) nmpc_->shift(in.since);
  nmpc_->prepare(nref_);
  StepCost c;
  c.cpu_s = thread_cpu_seconds() - cpu0;
  c.model_s = cost_model_.prepare_cost(nmpc_->stats());
  return c;
}

StepCost NmpcFlight::step(const ControlInput& in, Plan& plan) {
  const double cpu0 = thread_cpu_seconds();
  fill_state(*in.meas, x_);
  last_solve_.stats = nmpc_->feedback(x_);
  last_solve_.t = in.t;
  StepCost c;
  c.cpu_s = thread_cpu_seconds() - cpu0;
  c.model_s = cost_model_.feedback_cost(last_solve_.stats);
  // nmpc.delay after the measurement, or the feedback's wall time (delay
  // measured); with the computation on the simulated clock the fixed delay
  // only, after it
  const double fixed = s_.nmpc.delay_measured ? 0.0 : s_.nmpc.delay;
  if (in.timed) c.delay_s = fixed;
  else c.delay_s = s_.nmpc.delay_measured ? std::min(last_solve_.stats.feedback_time_s, s_.nmpc.horizon) : fixed;
  for (size_t i = 0; i < plan.uav.size(); ++i) {
    for (int k = 0; k <= nmpc_->nodes(); ++k) plan.uav[i][k] = nmpc_->uav_reference(static_cast<int>(i), k);
  }
  return c;
}

}  // namespace cablesim::sim
