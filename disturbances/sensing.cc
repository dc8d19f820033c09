#include "disturbances/sensing.h"

#include <cmath>

#include "common/so3.h"

namespace cablesim::disturbances {

using scenario::MeasuredState;

void copy_measurement(const bridge::Measurement& from, bridge::Measurement& to) {
  to.t = from.t;
  to.load = from.load;
  for (size_t i = 0; i < from.cables.size(); ++i) to.cables[i] = from.cables[i];
  for (size_t i = 0; i < from.uavs.size(); ++i) to.uavs[i] = from.uavs[i];
}

Sensors::Sensors(const scenario::SensingDisturbances& spec, unsigned seed, double timestep,
                 const bridge::Measurement& shape)
    : dt_(timestep),
      delay_steps_(static_cast<int>(std::lround(spec.delay / timestep))),
      noise_(spec.noise) {
  active_ = delay_steps_ > 0;
  for (const auto& n : noise_) active_ |= n.any();
  line_.assign(delay_steps_ + 1, shape);
  for (int k = 0; k < scenario::kMeasuredStates; ++k) rng_.emplace_back(seed, stream::sensing + k);
}

Vec3 Sensors::draw(int state) {
  const scenario::NoiseSpec& n = noise_[state];
  Random& g = rng_[state];
  Vec3 e;
  for (int j = 0; j < 3; ++j) e[j] = n.bias[j] + n.sigma[j] * g.normal();
  return e;
}

void Sensors::add_noise(bridge::Measurement& m) {
  auto on = [&](MeasuredState s) { return noise_[static_cast<int>(s)].any(); };
  auto e = [&](MeasuredState s) { return draw(static_cast<int>(s)); };
  // load
  if (on(MeasuredState::load_p)) m.load.p += e(MeasuredState::load_p);
  if (on(MeasuredState::load_v)) m.load.v += e(MeasuredState::load_v);
  if (on(MeasuredState::load_q)) m.load.q = quat_mul(m.load.q, quat_exp(e(MeasuredState::load_q))).normalized();
  if (on(MeasuredState::load_omega)) m.load.omega += e(MeasuredState::load_omega);
  // cables, each with its own draws
  for (auto& c : m.cables) {
    if (on(MeasuredState::cable_s)) c.s = (c.s + e(MeasuredState::cable_s)).normalized();
    if (on(MeasuredState::cable_r)) c.r += e(MeasuredState::cable_r);
    if (on(MeasuredState::cable_rdot)) c.r_dot += e(MeasuredState::cable_rdot);
  }
  // UAVs (the inner loops' states)
  for (auto& u : m.uavs) {
    if (on(MeasuredState::uav_p)) u.p += e(MeasuredState::uav_p);
    if (on(MeasuredState::uav_v)) u.v += e(MeasuredState::uav_v);
    if (on(MeasuredState::uav_q)) u.q = quat_mul(u.q, quat_exp(e(MeasuredState::uav_q))).normalized();
    if (on(MeasuredState::uav_omega)) u.omega += e(MeasuredState::uav_omega);
  }
}

void Sensors::process(const bridge::Measurement& clean, bridge::Measurement& out) {
  // the delay line: slot k % size holds the measurement of step k
  const long size = static_cast<long>(line_.size());
  copy_measurement(clean, line_[stored_ % size]);
  const long read = std::max(0L, stored_ - delay_steps_);
  ++stored_;
  copy_measurement(line_[read % size], out);
  add_noise(out);
}

}  // namespace cablesim::disturbances
