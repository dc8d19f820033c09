#include "disturbances/actuators.h"

namespace cablesim::disturbances {

namespace {
// event times are compared with this tolerance on the accumulated step time
constexpr double kTimeEps = 1e-9;
}  // namespace

ActuatorFaults::ActuatorFaults(const scenario::ActuatorDisturbances& spec, const models::ModelIndex& ix)
    : spec_(spec), active_(!spec.loss_of_effectiveness.empty() || !spec.dropout.empty()) {
  for (int i = 0; i < ix.n_uavs(); ++i) {
    for (int k = 0; k < 4; ++k) actuator_.push_back(ix.rotor[i][k]);
  }
  command_.assign(actuator_.size(), 0.0);
}

double ActuatorFaults::effectiveness(int uav, int rotor, double t) const {
  for (const auto& o : spec_.dropout) {
    if (o.uav == uav && t + kTimeEps >= o.start && t + kTimeEps < o.start + o.duration) return 0.0;
  }
  double eta = 1.0;
  for (const auto& l : spec_.loss_of_effectiveness) {
    if (l.uav != uav || t + kTimeEps < l.start) continue;
    for (int r : l.rotors) {
      if (r == rotor) eta *= l.effectiveness;
    }
  }
  return eta;
}

bool ActuatorFaults::apply(double t, bool fresh, mjData* d) {
  if (!active_) return false;
  bool changed = false;
  degraded_ = 0;
  for (size_t j = 0; j < actuator_.size(); ++j) {
    const int a = actuator_[j];
    if (fresh) command_[j] = d->ctrl[a];
    const double eta = effectiveness(static_cast<int>(j / 4), static_cast<int>(j % 4), t);
    degraded_ += eta < 1.0;
    const double u = eta * command_[j];
    if (u != d->ctrl[a]) {
      d->ctrl[a] = u;
      changed = true;
    }
  }
  return changed;
}

}  // namespace cablesim::disturbances
