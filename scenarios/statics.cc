// the statics of a scenario (initial positions, tensions and thrusts at rest)
// and the small queries of its structs.
#include <Eigen/Cholesky>

#include <algorithm>

#include "common/so3.h"
#include "scenarios/describe.h"
#include "scenarios/geometry.h"

namespace cablesim::scenario {

Arr3 solid_inertia(const LoadSpec& l) {
  const double m = l.mass, x = l.size[0], y = l.size[1], z = l.size[2];
  if (l.shape == LoadShape::box) return {m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12};
  if (l.shape == LoadShape::cylinder) {
    const double rr = x * x / 4;
    return {m * (3 * rr + z * z) / 12, m * (3 * rr + z * z) / 12, m * rr / 2};
  }
  return {0.1 * m * x * x, 0.1 * m * x * x, 0.1 * m * x * x};
}

bool ModelOverrides::any() const {
  return load_mass || load_mass_scale || load_inertia || load_inertia_scale || com_offset || !cable_length.empty() ||
         cable_length_scale || !attach.empty();
}

bool BackoffSpec::any() const { return tension || thrust || s_z || sigma || distance; }

void apply_backoff(const BackoffSpec& b, const ConstraintsSpec& limits, ConstraintsSpec& planned) {
  if (b.tension) planned.tension = {limits.tension.enabled, limits.tension.min + *b.tension,
                                    limits.tension.max - *b.tension};
  if (b.thrust) planned.thrust = {limits.thrust.enabled, limits.thrust.min + *b.thrust, limits.thrust.max - *b.thrust};
  if (b.s_z) planned.s_z_max = {limits.s_z_max.enabled, limits.s_z_max.value - *b.s_z};
  if (b.sigma) planned.sigma_max = {limits.sigma_max.enabled, limits.sigma_max.value - *b.sigma};
  if (b.distance) planned.min_distance = {limits.min_distance.enabled, limits.min_distance.value + *b.distance};
}

const char* measured_state_name(MeasuredState m) {
  static const char* names[kMeasuredStates] = {"load_p",     "load_v",  "load_q",  "load_omega",
                                               "cable_s",    "cable_r", "cable_rdot", "uav_p",
                                               "uav_v",      "uav_q",   "uav_omega"};
  const int k = static_cast<int>(m);
  return k >= 0 && k < kMeasuredStates ? names[k] : "unknown";
}

bool NoiseSpec::any() const {
  for (int k = 0; k < 3; ++k) {
    if (bias[k] != 0 || sigma[k] != 0) return true;
  }
  return false;
}

bool Disturbances::any() const {
  bool noisy = sensing.delay > 0;
  for (const auto& n : sensing.noise) noisy |= n.any();
  const auto& a = aerodynamics;
  return noisy || !actuators.loss_of_effectiveness.empty() || !actuators.dropout.empty() || a.density > 0 ||
         a.viscosity > 0 || !a.gusts.empty() || a.turbulence.enabled || computation.skip_probability > 0;
}

std::vector<Arr3> initial_attach_positions(const Scenario& s) {
  std::vector<Arr3> out;
  for (const auto& u : s.uavs) {
    const Arr3 a = rotate(s.load.quaternion, u.attach);
    out.push_back({s.load.position[0] + a[0], s.load.position[1] + a[1], s.load.position[2] + a[2]});
  }
  return out;
}

std::vector<double> static_cable_tensions(const Scenario& s) {
  const int n = static_cast<int>(s.uavs.size());
  Eigen::MatrixXd a(3, n);
  for (int i = 0; i < n; ++i) {
    const auto& p = s.uavs[i].attach;
    a.col(i) << 1.0, p[1] - s.load.com_offset[1], -(p[0] - s.load.com_offset[0]);
  }
  const Eigen::Vector3d b(s.load.mass * kGravity, 0, 0);
  const Eigen::VectorXd t = a.transpose() * (a * a.transpose()).ldlt().solve(b);
  return std::vector<double>(t.data(), t.data() + n);
}

std::vector<RopeSegmentStatics> static_rope(const Scenario& s, int i) {
  const int n = s.cable.segments;
  const double k_seg = s.cable.stiffness * n;
  const Arr3& d = s.initial_cable_directions.at(i);
  // from the load up: the force that pulls the bottom of a segment (first the
  // load's, along the cable direction), and the segment's weight at its middle
  Vec3 f = std::max(static_cable_tensions(s)[i], 0.0) * Vec3(d[0], d[1], d[2]);
  const Vec3 w(0, 0, -s.cable.mass / n * kGravity);
  std::vector<RopeSegmentStatics> out(n);
  for (int k = n - 1; k >= 0; --k) {
    // no moment about its top joint: the segment lies along f + w/2; the joint
    // carries f + w, its spring the axial part of it
    const Vec3 e = (f + 0.5 * w).normalized();
    f += w;
    out[k].axis = {e[0], e[1], e[2]};
    out[k].tension = f.dot(e);
    out[k].stretch = out[k].tension / k_seg;
  }
  return out;
}

std::vector<double> hover_thrusts(const Scenario& s) {
  std::vector<double> f = static_cable_tensions(s);
  for (size_t i = 0; i < f.size(); ++i) {
    // a rope's top carries the load's share and the rope's weight
    const double pull = s.cable.model == CableModel::rope ? static_rope(s, static_cast<int>(i)).front().tension
                                                           : std::max(f[i], 0.0);
    f[i] = s.uavs[i].mass * kGravity + pull;
  }
  return f;
}

std::vector<Arr3> initial_uav_positions(const Scenario& s) {
  const std::vector<Arr3> attach = initial_attach_positions(s);
  const std::vector<double> tension = static_cable_tensions(s);
  std::vector<Arr3> out;
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    Arr3 p = attach[i];
    if (s.cable.model == CableModel::rope) {
      // up the rope's static shape, each segment stretched by its tension
      const double len = s.uavs[i].cable_length / s.cable.segments;
      for (const RopeSegmentStatics& g : static_rope(s, static_cast<int>(i))) {
        for (int j = 0; j < 3; ++j) p[j] -= (len + g.stretch) * g.axis[j];
      }
    } else {
      // elastic cables start stretched by their share of the load's weight
      const Arr3& d = s.initial_cable_directions.at(i);
      const double stretch =
          s.cable.model == CableModel::elastic ? std::max(tension[i], 0.0) / s.cable.stiffness : 0.0;
      const double l = s.uavs[i].cable_length + stretch;
      for (int j = 0; j < 3; ++j) p[j] -= l * d[j];
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace cablesim::scenario
