// the checks of a scenario that its keys' ranges cannot make: shapes,
// geometry, events within the run, indices within the team, and the checks
// of one section that need the rest of the scenario. each fails at the key
// it is about (file, line, column and key path).
#include "scenarios/read_checks.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <string_view>

#include "scenarios/geometry.h"

namespace cablesim::scenario {

namespace {

// the node and key path of key in entry i of list `name` of the map r
struct EntryKey {
  YAML::Node node;
  std::string path;
};
EntryKey entry_key(const MapReader& r, const char* name, size_t i, const char* key) {
  const YAML::Node e = r.node()[name][i];
  const std::string path = r.path_of(name) + "[" + std::to_string(i) + "]";
  return e[key].IsDefined() ? EntryKey{e[key], path + "." + key} : EntryKey{e, path + "." + key};
}

void check_uav_index(const MapReader& r, const char* name, size_t i, int uav, int n) {
  if (uav < 0 || uav >= n) {
    const EntryKey k = entry_key(r, name, i, "uav");
    fail(r.source(), k.node, k.path,
         "UAV " + std::to_string(uav) + " does not exist (0 to " + std::to_string(n - 1) + ")");
  }
}

// an event's start: within the run, else it would never happen
void check_start(const MapReader& r, const char* name, size_t i, double start, const Scenario& s) {
  if (start >= s.duration) {
    std::ostringstream o;
    o << "starts at " << start << " s, not before the end of the run (duration " << s.duration << " s)";
    const EntryKey k = entry_key(r, name, i, "start");
    fail(r.source(), k.node, k.path, o.str());
  }
}

void check_gusts(const MapReader& r, const Scenario& s, const AeroDisturbances& a) {
  for (size_t i = 0; i < a.gusts.size(); ++i) {
    const Gust& g = a.gusts[i];
    check_start(r, "gusts", i, g.start, s);
    const EntryKey d = entry_key(r, "gusts", i, "duration");
    if (g.duration < 2 * s.physics.timestep) fail(r.source(), d.node, d.path, "a gust needs at least two physics timesteps");
    if (g.start + g.duration > s.duration + 1e-9) {
      std::ostringstream o;
      o << "the gust ends at " << g.start + g.duration << " s, after the end of the run (" << s.duration << " s)";
      fail(r.source(), d.node, d.path, o.str());
    }
    if (norm3(g.amplitude) == 0) {
      const EntryKey k = entry_key(r, "gusts", i, "amplitude");
      fail(r.source(), k.node, k.path, "a gust of zero amplitude");
    }
  }
}

void check_turbulence(const MapReader& r, const Scenario& s, const Turbulence& tb) {
  const YAML::Node t = r.node()["turbulence"];
  const std::string path = r.path_of("turbulence");
  if (norm3(tb.intensity) == 0) fail(r.source(), t["intensity"], path + ".intensity", "all zero: omit turbulence instead");
  for (int k = 0; k < 3; ++k) {
    if (tb.intensity[k] > 0 && tb.length_scale[k] / tb.airspeed < s.physics.timestep) {
      std::ostringstream o;
      o << "correlation time length_scale / airspeed = " << tb.length_scale[k] / tb.airspeed
        << " s is shorter than the physics timestep (" << s.physics.timestep << " s)";
      fail(r.source(), t["length_scale"], path + ".length_scale", o.str());
    }
  }
}

// is a point of the load frame inside the load's shape (shrunk by margin)?
bool inside_load(const LoadSpec& l, const Arr3& p, double margin) {
  const double hx = l.size[0] / 2 - margin, hy = l.size[1] / 2 - margin, hz = l.size[2] / 2 - margin;
  if (hx <= 0 || hy <= 0 || hz <= 0) return false;
  switch (l.shape) {
    case LoadShape::box:
      return std::abs(p[0]) < hx && std::abs(p[1]) < hy && std::abs(p[2]) < hz;
    case LoadShape::cylinder:
      return p[0] * p[0] + p[1] * p[1] < hx * hx && std::abs(p[2]) < hz;
    case LoadShape::sphere:
      return norm3(p) < hx;
  }
  return false;
}

void check_geometry(const Source& src, const YAML::Node& root, const Scenario& s) {
  const size_t n = s.uavs.size();
  const YAML::Node uavs = root["uavs"];
  auto uav_node = [&](size_t i) { return uavs.IsSequence() ? uavs[i] : uavs; };
  auto uav_path = [&](size_t i) { return uavs.IsSequence() ? "uavs[" + std::to_string(i) + "]" : std::string("uavs.ring"); };
  const std::vector<Arr3> pos = initial_uav_positions(s);
  for (size_t i = 0; i < n; ++i) {
    const Arr3& d = s.initial_cable_directions[i];
    const UavSpec& u = s.uavs[i];
    // sample the cable from the UAV to just short of its attach point
    for (int k = 0; k <= 200; ++k) {
      const double lam = u.cable_length * (k / 200.0) - 0.02 * (k / 200.0);
      const Arr3 w{pos[i][0] + lam * d[0] - s.load.position[0], pos[i][1] + lam * d[1] - s.load.position[1],
                   pos[i][2] + lam * d[2] - s.load.position[2]};
      if (inside_load(s.load, rotate_inverse(s.load.quaternion, w), 0.005)) {
        fail(src, uav_node(i), uav_path(i) + ".attach",
             "cable " + std::to_string(i) + " passes through the load (attach point and initial direction are incompatible)");
      }
    }
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Arr3 d{pos[i][0] - pos[j][0], pos[i][1] - pos[j][1], pos[i][2] - pos[j][2]};
      const double need = s.uavs[i].arm_length + s.uavs[j].arm_length;
      if (norm3(d) < need) {
        std::ostringstream o;
        o << "UAVs " << i << " and " << j << " start " << norm3(d) << " m apart, closer than their arms allow ("
          << need << " m)";
        fail(src, uav_node(j), uav_path(j), o.str());
      }
    }
  }
}


// the stretch mode between two rope segments (reduced mass m/2) must be
// resolved by the step, for its spring and (explicit integrators) its damper
void check_rope(const Source& src, const YAML::Node& root, const Scenario& s) {
  const double k_seg = s.cable.stiffness * s.cable.segments, b_seg = s.cable.damping * s.cable.segments;
  const double m_red = 0.5 * s.cable.mass / s.cable.segments, dt = s.physics.timestep;
  const YAML::Node c = root["cable"];
  if (std::sqrt(k_seg / m_red) * dt > 1.0) {
    std::ostringstream o;
    o << "rope too stiff for the timestep: its segments oscillate at " << std::sqrt(k_seg / m_red)
      << " rad/s, which needs timestep <= " << std::sqrt(m_red / k_seg)
      << " s (or lower stiffness, fewer segments, more mass)";
    fail(src, c["stiffness"].IsDefined() ? c["stiffness"] : c, "cable.stiffness", o.str());
  }
  // (the implicit integrator integrates joint damping implicitly: any damping)
  if (s.physics.integrator != Integrator::implicit && b_seg / m_red * dt > 1.0) {
    std::ostringstream o;
    o << "rope damping too high for the timestep: needs timestep <= " << m_red / b_seg
      << " s (or lower damping, fewer segments, more mass, or integrator: implicit)";
    fail(src, c["damping"].IsDefined() ? c["damping"] : c, "cable.damping", o.str());
  }
}

// every back-off of nmpc.backoff: its limit is on, and the bound it plans
// keeps a non-empty range
void check_backoff(const Source& src, const YAML::Node& root, const Scenario& s) {
  const BackoffSpec& b = s.nmpc.backoff;
  const ConstraintsSpec& lim = s.limits;
  const ConstraintsSpec& plan = s.nmpc.constraints;
  const YAML::Node node = root["nmpc"]["backoff"];
  auto check = [&](const std::optional<double>& x, const char* key, const char* limit, bool on, bool empty,
                   const std::string& planned) {
    if (!x) return;
    const std::string path = std::string("nmpc.backoff.") + key;
    if (!on) fail(src, node[key], path, std::string("limits.") + limit + " is off: there is no limit to back off from");
    if (empty) fail(src, node[key], path, "empties the range of the bound it plans: " + planned);
  };
  std::ostringstream t, f, z;
  t << "tension in [" << plan.tension.min << ", " << plan.tension.max << "] N";
  f << "thrust in [" << plan.thrust.min << ", " << plan.thrust.max << "] N";
  z << "s_z <= " << plan.s_z_max.value << ", below -1";
  check(b.tension, "tension", "tension", lim.tension.enabled, plan.tension.min >= plan.tension.max, t.str());
  check(b.thrust, "thrust", "thrust", lim.thrust.enabled, plan.thrust.min >= plan.thrust.max, f.str());
  check(b.s_z, "s_z", "s_z_max", lim.s_z_max.enabled, plan.s_z_max.value <= -1, z.str());
  check(b.sigma, "sigma", "sigma_max", lim.sigma_max.enabled, false, "");
  check(b.distance, "distance", "min_distance", lim.min_distance.enabled, false, "");
}

}  // namespace

void check_triangle(MapReader& r, const std::string& key, const Arr3& j) {
  if (j[0] + j[1] < j[2] - 1e-12 || j[1] + j[2] < j[0] - 1e-12 || j[0] + j[2] < j[1] - 1e-12) {
    r.fail_at(key, "principal moments violate the triangle inequality");
  }
}

namespace {

// a Python identifier of ASCII letters, digits and underscores, not starting with a digit
bool identifier(std::string_view w) {
  if (w.empty() || std::isdigit(static_cast<unsigned char>(w[0]))) return false;
  for (char c : w)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

}  // namespace

void check_read(MapReader& r, const PythonSpec& p) {
  for (size_t a = 0, b = 0; b != std::string::npos; a = b + 1) {
    b = p.module.find('.', a);
    if (!identifier(std::string_view(p.module).substr(a, b == std::string::npos ? b : b - a)))
      r.fail_at("module", "expected a Python module's dotted name, not '" + p.module + "'");
  }
  if (!identifier(p.class_name)) r.fail_at("class", "expected a Python class's name, not '" + p.class_name + "'");
}

void check_read(MapReader& r, const LoadSpec& l) {
  // at load.shape.size, or at load.shape where the size is the default
  const auto size_error = [&](const char* what) {
    const YAML::Node shape = r.node()["shape"];
    fail(r.source(), shape["size"].IsDefined() ? shape["size"] : shape, r.path_of("shape") + ".size", what);
  };
  if (l.shape == LoadShape::cylinder && l.size[0] != l.size[1]) size_error("a cylinder needs size [diameter, diameter, height]");
  if (l.shape == LoadShape::sphere && (l.size[0] != l.size[1] || l.size[0] != l.size[2])) {
    size_error("a sphere needs size [diameter, diameter, diameter]");
  }
  check_triangle(r, "inertia", l.inertia);
}

void check_read(MapReader& r, const UavSection& u) {
  // triangle inequality on principal moments: a physical rigid body
  const auto& j = u.u.inertia;
  if (j[0] + j[1] < j[2] || j[1] + j[2] < j[0] || j[0] + j[2] < j[1]) {
    r.fail_at("inertia", "principal moments violate the triangle inequality");
  }
  // the rotors must at least carry the vehicle
  if (4.0 * u.u.rotor_max_thrust <= u.u.mass * kGravity) {
    std::ostringstream o;
    o << "4 rotors (" << 4.0 * u.u.rotor_max_thrust << " N) cannot carry the UAV's weight (" << u.u.mass * kGravity
      << " N)";
    r.fail_at("rotor_max_thrust", o.str());
  }
}

void check_read(MapReader& r, const CableSpec& c) {
  if (c.model == CableModel::rope && c.mass <= 0) r.fail_at("mass", "a rope needs a positive mass per cable");
}

void check_read(MapReader& r, const VideoSpec& v) {
  try {
    v.validate();
  } catch (const std::invalid_argument& e) {
    fail(r.source(), r.node(), r.path(), e.what());
  }
}

void check_read(MapReader& r, const InScenario<InnerLoopSpec>& il) {
  if (1.0 / il.x.rate < il.s.physics.timestep * (1 - 1e-9)) {
    r.fail_at("rate", "faster than the physics (1 / physics.timestep)");
  }
}

void check_read(MapReader& r, const InScenario<NmpcSpec>& n) {
  const YAML::Node model = r.take("model");
  MapReader m(r.source(), model, r.path_of("model"));
  // a value and its scale factor exclude each other
  for (const auto& [a, b] : {std::pair{"load_mass", "load_mass_scale"}, std::pair{"load_inertia", "load_inertia_scale"},
                             std::pair{"cable_length", "cable_length_scale"}}) {
    if (m.has(a) && m.has(b)) m.fail_at(b, std::string("give either ") + a + " or " + b + ", not both");
  }
  const ModelOverrides& o = n.x.model;
  if (o.load_inertia) check_triangle(m, "load_inertia", *o.load_inertia);
  const ConstraintsSpec& c = n.x.constraints;
  if (c.tension_rate_max.enabled && !c.tension.enabled) {
    MapReader cr(r.source(), r.take("constraints"), r.path_of("constraints"));
    cr.fail_at("tension_rate_max", "bounds the step of the planned tension: needs the tension constraint");
  }
  if (o.any() && n.s.controller == ControllerKind::hover) {
    fail(r.source(), model, m.path(), "the hover controller has no NMPC model to change");
  }
}

void check_read(MapReader& r, const InScenario<ActuatorDisturbances>& in) {
  const Scenario& s = in.s;
  const ActuatorDisturbances& a = in.x;
  const int n = static_cast<int>(s.uavs.size());
  for (size_t i = 0; i < a.loss_of_effectiveness.size(); ++i) {
    const RotorLoss& l = a.loss_of_effectiveness[i];
    check_uav_index(r, "loss_of_effectiveness", i, l.uav, n);
    for (size_t k = 0; k < l.rotors.size(); ++k) {
      for (size_t j = 0; j < i; ++j) {
        const RotorLoss& other = a.loss_of_effectiveness[j];
        for (int q : other.rotors) {
          if (other.uav != l.uav || q != l.rotors[k]) continue;
          const EntryKey e = entry_key(r, "loss_of_effectiveness", i, "rotors");
          fail(r.source(), e.node[k], e.path + "[" + std::to_string(k) + "]",
               "rotor " + std::to_string(q) + " of UAV " + std::to_string(l.uav) +
                   " already has a loss of effectiveness");
        }
      }
    }
    check_start(r, "loss_of_effectiveness", i, l.start, s);
  }
  for (size_t i = 0; i < a.dropout.size(); ++i) {
    const Dropout& d = a.dropout[i];
    check_uav_index(r, "dropout", i, d.uav, n);
    check_start(r, "dropout", i, d.start, s);
    if (d.duration < s.physics.timestep) {
      const EntryKey k = entry_key(r, "dropout", i, "duration");
      fail(r.source(), k.node, k.path, "shorter than one physics timestep: the dropout could fall between two steps");
    }
  }
}

void check_read(MapReader& r, const InScenario<AeroDisturbances>& in) {
  const Scenario& s = in.s;
  const AeroDisturbances& a = in.x;
  check_gusts(r, s, a);
  if (a.turbulence.enabled) check_turbulence(r, s, a.turbulence);
  // MuJoCo's wind acts only through the fluid forces
  if (a.density == 0 && a.viscosity == 0) {
    const char* why = "wind acts only through the fluid forces: set density (air: 1.2 kg/m^3) or viscosity";
    if (norm3(a.wind) > 0) r.fail_at("wind", why);
    if (!a.gusts.empty()) r.fail_at("gusts", why);
    if (a.turbulence.enabled) r.fail_at("turbulence", why);
  }
}

void check_read(MapReader& r, const InScenario<SensingDisturbances>& in) {
  const Scenario& s = in.s;
  const SensingDisturbances& sn = in.x;
  if (sn.delay > 0 && std::lround(sn.delay / s.physics.timestep) == 0) {
    r.fail_at("delay", "shorter than half a physics timestep: it would round to no delay");
  }
  bool noisy = sn.delay > 0;
  for (const auto& ns : sn.noise) noisy |= ns.any();
  if (s.controller == ControllerKind::hover && noisy) {
    fail(r.source(), r.node(), r.path(), "the hover controller measures nothing: sensing would be ignored");
  }
}

void check_read(MapReader& r, const InScenario<ComputationDisturbances>& in) {
  const Scenario& s = in.s;
  const ComputationDisturbances& c = in.x;
  if (s.controller == ControllerKind::hover && c.skip_probability > 0) {
    r.fail_at("skip_probability", "the hover controller has no NMPC updates to skip");
  }
}

void check_read(MapReader& top, const Scenario& s) {
  // a name is a folder of out/: letters, digits, _, - and ., not . or .. alone
  const bool word = !s.name.empty() && s.name.size() <= 128 &&
                    s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") ==
                        std::string::npos;
  if (!word || s.name == "." || s.name == "..") {
    top.fail_at("name", "must be a word of letters, digits, _, - and . (not . or .. alone), at most 128 characters");
  }
  const YAML::Node& root = top.node();
  if (s.cable.model == CableModel::rope) check_rope(top.source(), root, s);
  check_geometry(top.source(), root, s);
  check_backoff(top.source(), root, s);
  if (s.ground_height) {
    const double lowest = s.load.position[2] - norm3(s.load.size) / 2;
    if (lowest <= *s.ground_height) {
      fail(top.source(), root["ground_height"], "ground_height", "the load starts at or below the floor");
    }
  }
}

}  // namespace cablesim::scenario
