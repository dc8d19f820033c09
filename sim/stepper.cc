#include "sim/stepper.h"

namespace cablesim::sim {

CommandMode command_mode(scenario::CommandKind k) {
  return k == scenario::CommandKind::position ? CommandMode::position : CommandMode::attitude;
}

ExternalFlight::ExternalFlight(const scenario::Scenario& s) : spec_(s.python), cmd_(s.uavs.size()) {}

void ExternalFlight::mark() { cpu0_ = thread_cpu_seconds(); }

StepCost ExternalFlight::cost_since_mark() const {
  StepCost cost;
  cost.cpu_s = thread_cpu_seconds() - cpu0_;
  cost.delay_s = spec_.delay;
  return cost;
}

StepCost ExternalFlight::step(const ControlInput&, Plan& plan) {
  for (size_t i = 0; i < plan.uav.size(); ++i) plan.uav[i][0] = cmd_[i];
  return cost_since_mark();
}

Stepper::Stepper(const scenario::Scenario& s, const RunOptions& opt) : s_(s), opt_(opt), folder_(opt.out_dir) {
  auto ctl = std::make_unique<ExternalFlight>(s_);
  ctl_ = ctl.get();
  try {
    run_ = std::make_unique<Run>(s_, opt_, folder_.dir(), std::move(ctl));
  } catch (...) {
    // what was written before the failure replaces an older run's files
    folder_.try_publish();
    closed_ = true;
    throw;
  }
}

Stepper::~Stepper() {
  if (closed_) return;
  try {
    close();
  } catch (const std::exception&) {
  }
}

bool Stepper::advance() {
  if (ended_) return false;
  RunLoop& loop = run_->loop();
  while (loop.begin_step()) {
    if (loop.control_due()) {
      at_tick_ = true;
      ctl_->mark();
      return true;
    }
    if (!loop.end_step(opt_.stop)) break;
  }
  ended_ = true;
  return false;
}

bool Stepper::finish_tick() {
  if (!at_tick_ || ended_) return false;
  at_tick_ = false;
  if (run_->loop().end_step(opt_.stop)) return true;
  ended_ = true;
  return false;
}

void Stepper::fail(const std::string& why) {
  if (ended_) return;
  run_->loop().end_run(RunStatus::crashed, why);
  at_tick_ = false;
  ended_ = true;
}

RunResult Stepper::close() {
  if (closed_) return result_;
  closed_ = true;
  if (!ended_) run_->loop().end_run(RunStatus::interrupted, "closed before the end");
  ended_ = true;
  result_ = folder_.publish_after([&] {
    RunResult r = run_->finish();
    run_.reset();  // its files closed before they move
    return r;
  });
  return result_;
}

}  // namespace cablesim::sim
