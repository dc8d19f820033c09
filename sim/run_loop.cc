#include "sim/run_loop.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace cablesim::sim {

namespace {

// the load or a UAV touching the floor, or two UAVs touching
bool crashed(const mjModel* m, const mjData* d, const models::ModelIndex& ix, std::string& why) {
  for (int c = 0; c < d->ncon; ++c) {
    const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
    if (ix.floor_geom >= 0 && (g1 == ix.floor_geom || g2 == ix.floor_geom)) {
      why = std::string("'") + mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g1 == ix.floor_geom ? g2 : g1]) + "' hit the floor";
      return true;
    }
    const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
    bool u1 = false, u2 = false;
    for (int b : ix.uav_body) {
      u1 |= b == b1;
      u2 |= b == b2;
    }
    if (u1 && u2) {
      why = std::string("'") + mj_id2name(m, mjOBJ_BODY, b1) + "' and '" + mj_id2name(m, mjOBJ_BODY, b2) + "' collided";
      return true;
    }
  }
  return false;
}

}  // namespace

RunLoop::RunLoop(const scenario::Scenario& s, Physics& physics) : RunLoop(s, physics, nullptr) {}

RunLoop::RunLoop(const scenario::Scenario& s, Physics& physics, std::unique_ptr<FlightController> controller)
    : s_(s),
      phys_(physics),
      wind_(s.disturbances.aerodynamics, s.seed, s.physics.timestep),
      faults_(s.disturbances.actuators, physics.index()),
      truth_bridge_(physics.model(), physics.index(), s),
      truth_meas_(truth_bridge_.make_measurement()),
      truth_metrics_(physics.index()),
      truth_(truth_metrics_.make_truth()),
      reference_(s.reference),
      steps_(std::lround(s.duration / s.physics.timestep)),
      log_every_(std::max(1L, std::lround(1.0 / (s.log.rate * s.physics.timestep)))) {
  // how the UAVs fly: the controller the scenario names (or the caller's), in the closed loop
  loop_ = controller ? std::make_unique<ClosedLoop>(s, physics, std::move(controller))
                     : std::make_unique<ClosedLoop>(s, physics);
  view_.m = physics.model();
  view_.d = physics.data();
  view_.truth_meas = &truth_meas_;
  view_.truth = &truth_;
  view_.ref = reference_.at(physics.time());
}

void RunLoop::start(const std::filesystem::path& dir) {
  const RunContext c{s_, phys_, loop_.get(), dir, view_};
  for (RunObserver* o : observers_) o->on_start(c);
}

StepStatus RunLoop::advance_sense() {
  mjData* d = phys_.data();
  if (wind_.varies()) {
    const Vec3& w = wind_.step(d->time);
    phys_.set_wind(w[0], w[1], w[2]);
  }
  const StepStatus st = phys_.forward();
  if (st != StepStatus::ok) return st;
  due_ = loop_->sense(d);
  return st;
}

StepStatus RunLoop::advance_act() {
  mjData* d = phys_.data();
  // new commands from the closed loop, then the actuator faults between
  // them and the motors
  if (due_) loop_->control();
  due_ = false;
  const bool fresh = loop_->act(d);
  StepStatus st = StepStatus::ok;
  const bool faulted = faults_.apply(d->time, fresh, d);
  if (fresh || faulted) st = phys_.refresh_acceleration();
  return st;
}

void RunLoop::observe() {
  const mjData* d = phys_.data();
  truth_bridge_.measure(d, truth_meas_);
  view_.k = k_;
  view_.ref = reference_.at(d->time);
  truth_metrics_.compute(d, truth_meas_, view_.ref.p, view_.ref.q, truth_);
  view_.degraded_rotors = faults_.degraded_rotors();
  if (const SolveRecord* sr = loop_->new_solve()) {
    for (RunObserver* o : observers_) o->on_solve(*sr);
  }
  for (RunObserver* o : observers_) o->on_step(view_);
  if (k_ % log_every_ == 0) {
    for (RunObserver* o : observers_) o->on_log(view_);
  }
}

bool RunLoop::finish(RunStatus s, const char* what) {
  status_ = s;
  reason_ = std::string(what) + " at t = " + std::to_string(phys_.time()) + " s";
  ended_ = true;
  return false;
}

bool RunLoop::step(const std::atomic<bool>* stop) { return begin_step() && end_step(stop); }

bool RunLoop::begin_step() {
  if (ended_) return false;
  if (advance_sense() != StepStatus::ok) return finish(RunStatus::diverged, "non-finite state or acceleration");
  return true;
}

bool RunLoop::end_step(const std::atomic<bool>* stop) {
  if (ended_) return false;
  if (advance_act() != StepStatus::ok) return finish(RunStatus::diverged, "non-finite state or acceleration");
  // a controller that cannot go on (a Python controller that raised) ends the run
  if (const char* why = loop_->controller().failure()) return finish(RunStatus::crashed, why);
  observe();
  if (write_failed()) return false;
  if (crashed(phys_.model(), phys_.data(), phys_.index(), reason_)) {
    status_ = RunStatus::crashed;
    ended_ = true;
    return false;
  }
  if (k_ == steps_) {
    ended_ = true;
    return false;
  }
  if (stop && stop->load()) return finish(RunStatus::interrupted, "interrupted");
  if (phys_.integrate() != StepStatus::ok) return finish(RunStatus::diverged, "non-finite state after integration");
  ++k_;
  return true;
}

bool RunLoop::write_failed() {
  for (const RunObserver* o : observers_) {
    if (const OutputFile* f = o->failed_file()) {
      status_ = RunStatus::io_error;
      // the file by its name in the run folder (the run writes into a temporary one)
      const std::string name = std::filesystem::path(f->path()).filename().string();
      reason_ = "cannot write " + name + ": " + std::strerror(f->error()) + " at t = " + std::to_string(phys_.time()) + " s";
      ended_ = true;
      return true;
    }
  }
  return false;
}

void RunLoop::close() {
  for (RunObserver* o : observers_) o->on_close();
  if (status_ != RunStatus::io_error) write_failed();
}

void RunLoop::report(RunSummary& r) const {
  r.status = status_;
  r.reason = reason_;
  r.simulated_time = phys_.time();
  r.warnings = phys_.warnings();
  for (const RunObserver* o : observers_) o->report(r);
}

void RunLoop::end(const RunSummary& r) {
  for (RunObserver* o : observers_) o->on_end(r);
}

}  // namespace cablesim::sim
