#include "scenarios/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "scenarios/describe.h"
#include "scenarios/geometry.h"
#include "scenarios/yaml_reader.h"

namespace cablesim::scenario {

namespace {


// a unit quaternion check with a tolerance for hand-typed digits; returns it normalised
Arr4 unit_quaternion(MapReader& r, const std::string& key, const Arr4& def) {
  Arr4 q = r.vec4(key, def, -1.5, 1.5);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(n - 1.0) > 1e-3) {
    std::ostringstream o;
    o << "quaternion must have unit norm (w x y z), its norm is " << n;
    r.fail_at(key, o.str());
  }
  for (double& c : q) c /= n;
  return q;
}

// principal moments of a physical rigid body
void check_triangle(MapReader& r, const std::string& key, const Arr3& j) {
  if (j[0] + j[1] < j[2] - 1e-12 || j[1] + j[2] < j[0] - 1e-12 || j[0] + j[2] < j[1] - 1e-12) {
    r.fail_at(key, "principal moments violate the triangle inequality");
  }
}

// a soft constraint given as a value, a [min, max] pair, or off
bool constraint_on(MapReader& r, const std::string& key) {
  if (!r.has(key)) return true;
  const YAML::Node n = r.node()[key];
  if (n.IsScalar()) {
    bool b = true;
    if (YAML::convert<bool>::decode(n, b) && !b) {
      r.take(key);
      return false;
    }
  }
  return true;
}

void read_bounds(MapReader& r, const std::string& key, double& lo, double& hi, double range) {
  if (!r.has(key)) {
    r.take(key);
    return;
  }
  const auto v = as_numbers(r.source(), r.take(key), r.path_of(key), 2, -range, range);
  if (v[0] > v[1]) r.fail_at(key, "expected [min, max] with min <= max");
  lo = v[0];
  hi = v[1];
}

// the reader of a section's description (describe.h): every key typed,
// range-checked and consumed, defaults from the struct
class Reader {
 public:
  explicit Reader(MapReader& r) : r_(r) {}
  void number(const Key& k, double& x, Applies a = {}) {
    if (applies(k, a)) x = r_.number(k.name, x, k.range.lo, k.range.hi);
  }
  void integer(const Key& k, int& x, Applies a = {}) {
    if (applies(k, a)) x = r_.integer(k.name, x, static_cast<int>(k.range.lo), static_cast<int>(k.range.hi));
  }
  void flag(const Key& k, bool& x) { x = r_.boolean(k.name, x); }
  void word(const Key& k, std::string& x) { x = r_.text(k.name, x); }
  void vec3(const Key& k, Arr3& x, Applies a = {}) {
    if (applies(k, a)) x = r_.vec3(k.name, x, k.range.lo, k.range.hi);
  }
  void quaternion(const Key& k, Arr4& x) { x = unit_quaternion(r_, k.name, x); }
  template <class E, size_t N>
  void choice(const Key& k, E& x, const Names<E, N>& names) {
    const std::vector<std::string> allowed(names.words.begin(), names.words.end());
    names.parse(r_.choice(k.name, names(x), allowed), x);
  }
  // `false` switches a constraint off (its bounds keep their defaults)
  void bounds(const Key& k, BoundPair& b) {
    b.enabled = constraint_on(r_, k.name);
    if (b.enabled) read_bounds(r_, k.name, b.min, b.max, k.range.hi);
  }
  void bound(const Key& k, Bound& b) {
    b.enabled = constraint_on(r_, k.name);
    if (b.enabled) b.value = r_.number(k.name, b.value, k.range.lo, k.range.hi);
  }
  template <class T>
  void section(const char* name, const char*, T&& x) {
    MapReader sub(r_.source(), r_.take(name), r_.path_of(name));
    read_section(sub, x);
  }
  template <class F>
  void compute(F&& f) {
    f();
  }
  // reads a whole section from its map
  template <class T>
  static void read_section(MapReader& r, T&& x) {
    Reader v(r);
    describe(v, x);
    r.finish();
  }

 private:
  // a key its section does not take here is an error if given
  bool applies(const Key& k, Applies a) {
    if (a.yes) return true;
    if (r_.has(k.name)) r_.fail_at(k.name, a.why);
    return false;
  }
  MapReader& r_;
};

// a params struct's own validation, reported at its section
template <class F>
void validated(MapReader& r, F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    fail(r.source(), r.node(), r.path(), e.what());
  }
}

LoadSpec read_load(MapReader& r) {
  LoadSpec l;
  Reader v(r);
  describe(v, l);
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
  r.finish();
  return l;
}

void read_uav(MapReader& r, UavSpec& u, bool entry) {
  if (entry && !r.has("attach")) r.fail_at("attach", "required key is missing");
  Reader v(r);
  describe(v, UavSection{u, entry});
  // triangle inequality on principal moments: a physical rigid body
  const auto& j = u.inertia;
  if (j[0] + j[1] < j[2] || j[1] + j[2] < j[0] || j[0] + j[2] < j[1]) {
    r.fail_at("inertia", "principal moments violate the triangle inequality");
  }
  r.finish();
}

// uavs: a list of 2 to 10 entries, or the ring shorthand
void read_uavs(MapReader& top, Scenario& s) {
  // defaults shared by every UAV
  UavSpec defaults;
  {
    MapReader r(top.source(), top.take("uav"), "uav");
    read_uav(r, defaults, false);
  }
  if (!top.has("uavs")) top.fail_at("uavs", "required key is missing (a list of 2 to 10 UAVs, or {ring: ...})");
  const YAML::Node list = top.take("uavs");
  const Source& src = top.source();
  if (list.IsMap()) {
    MapReader outer(src, list, "uavs");
    if (!outer.has("ring")) outer.fail_at("ring", "expected a list of UAVs or {ring: {count, radius, cable_length}}");
    MapReader ring(src, outer.take("ring"), "uavs.ring");
    if (!ring.has("radius")) ring.fail_at("radius", "required key is missing");
    RingSpec rs;
    rs.cable_length = defaults.cable_length;
    Reader::read_section(ring, rs);
    outer.finish();
    const double offset = rs.angle_offset * kPi / 180;
    for (int i = 0; i < rs.count; ++i) {
      UavSpec u = defaults;
      const double a = offset + 2 * kPi * i / rs.count;
      u.attach = {rs.radius * std::cos(a), rs.radius * std::sin(a), rs.height};
      u.cable_length = rs.cable_length;
      s.uavs.push_back(u);
    }
    return;
  }
  if (!list.IsSequence()) fail(src, list, "uavs", "expected a list of UAVs or {ring: ...}");
  if (list.size() < 2 || list.size() > 10) {
    fail(src, list, "uavs", "needs 2 to 10 UAVs, got " + std::to_string(list.size()));
  }
  for (size_t i = 0; i < list.size(); ++i) {
    MapReader r(src, list[i], "uavs[" + std::to_string(i) + "]");
    UavSpec u = defaults;
    read_uav(r, u, true);
    s.uavs.push_back(u);
  }
}

CableSpec read_cable(MapReader& r) {
  CableSpec c;
  Reader v(r);
  describe(v, c);
  if (c.model == CableModel::rope && c.mass <= 0) r.fail_at("mass", "a rope needs a positive mass per cable");
  r.finish();
  return c;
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

void check_geometry(const Source& src, const YAML::Node& root, Scenario& s) {
  const size_t n = s.uavs.size();
  const YAML::Node dirs = root["initial_cable_directions"];
  if (s.initial_cable_directions.empty()) {
    s.initial_cable_directions.assign(n, Arr3{0, 0, -1});
  } else if (s.initial_cable_directions.size() != n) {
    fail(src, dirs, "initial_cable_directions",
         "needs one direction per UAV (" + std::to_string(n) + "), got " +
             std::to_string(s.initial_cable_directions.size()));
  }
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


void read_reference(MapReader& r, Scenario& s) {
  ReferenceSpec& ref = s.reference;
  // defaults: hold the initial pose with every cable carrying an equal share
  const Arr3 c = rotate(s.load.quaternion, s.load.com_offset);
  const Arr3 com{s.load.position[0] + c[0], s.load.position[1] + c[1], s.load.position[2] + c[2]};
  ref.tension = r.number("tension", s.load.mass * kGravity / s.uavs.size(), 0, 1e4);
  const bool constant = r.has("position") || r.has("quaternion");
  if (constant && r.has("waypoints")) {
    r.fail_at("waypoints", "give either position/quaternion or waypoints, not both");
  }
  if (!r.has("waypoints")) {
    r.take("waypoints");
    Waypoint w;
    w.position = r.vec3("position", com, -1e4, 1e4);
    w.quaternion = unit_quaternion(r, "quaternion", s.load.quaternion);
    ref.waypoints.push_back(w);
    r.finish();
    return;
  }
  r.take("position");
  r.take("quaternion");
  const YAML::Node list = r.take("waypoints");
  const std::string path = r.path_of("waypoints");
  if (!list.IsSequence() || list.size() == 0) fail(r.source(), list, path, "expected a non-empty list");
  for (size_t i = 0; i < list.size(); ++i) {
    MapReader w(r.source(), list[i], path + "[" + std::to_string(i) + "]");
    Waypoint p;
    p.t = w.required_number("t", 0, 3600);
    if (!ref.waypoints.empty() && p.t <= ref.waypoints.back().t) w.fail_at("t", "waypoint times must increase");
    if (!w.has("position")) w.fail_at("position", "required key is missing");
    p.position = w.vec3("position", com, -1e4, 1e4);
    p.quaternion = unit_quaternion(w, "quaternion", ref.waypoints.empty() ? s.load.quaternion : ref.waypoints.back().quaternion);
    w.finish();
    ref.waypoints.push_back(p);
  }
  r.finish();
}

// a list of exactly one entry per UAV under key, each read by item(node, path)
template <class F>
void per_uav(MapReader& r, const std::string& key, size_t n, F&& item) {
  const YAML::Node list = r.take(key);
  const std::string path = r.path_of(key);
  if (!list.IsSequence() || list.size() != n) {
    fail(r.source(), list, path, "expected a list of one entry per UAV (" + std::to_string(n) + ")");
  }
  for (size_t i = 0; i < n; ++i) item(list[i], path + "[" + std::to_string(i) + "]");
}

// nmpc.model: the NMPC's nominal values where they differ from the truth
void read_model_overrides(MapReader& r, Scenario& s) {
  ModelOverrides& o = s.nmpc.model;
  const size_t n = s.uavs.size();
  for (const auto& [a, b] : {std::pair{"load_mass", "load_mass_scale"}, std::pair{"load_inertia", "load_inertia_scale"},
                             std::pair{"cable_length", "cable_length_scale"}}) {
    if (r.has(a) && r.has(b)) r.fail_at(b, std::string("give either ") + a + " or " + b + ", not both");
  }
  auto opt_number = [&](const char* key, std::optional<double>& out, double lo, double hi) {
    if (r.has(key)) out = r.number(key, 0, lo, hi);
    else r.take(key);
  };
  opt_number("load_mass", o.load_mass, 0.01, 1e4);
  opt_number("load_mass_scale", o.load_mass_scale, 0.1, 10);
  opt_number("load_inertia_scale", o.load_inertia_scale, 0.1, 10);
  opt_number("cable_length_scale", o.cable_length_scale, 0.5, 2);
  if (r.has("load_inertia")) {
    o.load_inertia = r.vec3("load_inertia", {}, 1e-6, 1e5);
    check_triangle(r, "load_inertia", *o.load_inertia);
  } else {
    r.take("load_inertia");
  }
  if (r.has("com_offset")) o.com_offset = r.vec3("com_offset", {}, -50, 50);
  else r.take("com_offset");
  if (r.has("cable_length")) {
    const auto v = as_numbers(r.source(), r.take("cable_length"), r.path_of("cable_length"), n, 0.05, 100);
    o.cable_length.assign(v.begin(), v.end());
  } else {
    r.take("cable_length");
  }
  if (r.has("attach")) {
    per_uav(r, "attach", n, [&](const YAML::Node& node, const std::string& path) {
      const auto v = as_numbers(r.source(), node, path, 3, -100, 100);
      o.attach.push_back({v[0], v[1], v[2]});
    });
  } else {
    r.take("attach");
  }
  if (o.any() && s.controller != ControllerKind::nmpc) {
    fail(r.source(), r.node(), r.path(), "the hover controller has no NMPC model to change");
  }
  r.finish();
}

void read_nmpc(MapReader& r, Scenario& s) {
  NmpcSpec& spec = s.nmpc;
  spec.rate = r.number("rate", spec.rate, 0.1, 10000);
  if (r.has("delay") && r.node()["delay"].IsScalar() && r.node()["delay"].Scalar() == "measured") {
    r.take("delay");
    spec.delay_measured = true;
  } else {
    spec.delay = r.number("delay", 0.0, 0.0, 10.0);
  }
  spec.horizon = r.number("horizon", spec.horizon, 0.01, 60);
  spec.nodes = r.integer("nodes", spec.nodes, 1, 200);
  Reader v(r);
  v.section("weights", "", spec.weights);
  v.section("constraints", "", ConstraintsSection{spec.constraints, true});
  v.section("slack", "", spec.slack);
  v.section("solver", "", spec.solver);
  v.section("integral", "", spec.integral);
  {
    MapReader mr(r.source(), r.take("model"), r.path_of("model"));
    read_model_overrides(mr, s);
  }
  r.finish();
}

void read_inner_loop(MapReader& r, Scenario& s) {
  Reader v(r);
  describe(v, s.inner_loop);
  if (1.0 / s.inner_loop.rate < s.physics.timestep * (1 - 1e-9)) {
    r.fail_at("rate", "faster than the physics (1 / physics.timestep)");
  }
  r.finish();
}

void read_video(MapReader& r, Scenario& s) {
  Reader v(r);
  describe(v, s.video);
  validated(r, [&] { s.video.validate(); });
  r.finish();
}

// ---- disturbances

// a required index into [0, count)
int read_index(MapReader& r, const std::string& key, int count, const std::string& what) {
  if (!r.has(key)) r.fail_at(key, "required key is missing");
  const int v = r.integer(key, 0, -1000000, 1000000);
  if (v < 0 || v >= count) {
    r.fail_at(key, what + " " + std::to_string(v) + " does not exist (0 to " + std::to_string(count - 1) + ")");
  }
  return v;
}

// a number for every component, or a list of 3
Arr3 vec3_or_number(MapReader& r, const std::string& key, double lo, double hi) {
  if (r.has(key) && r.node()[key].IsScalar()) {
    const double v = r.number(key, 0, lo, hi);
    return {v, v, v};
  }
  return r.vec3(key, {0, 0, 0}, lo, hi);
}

// the start of an event: within the run, else it would never happen
double event_start(MapReader& r, const Scenario& s) {
  const double t = r.required_number("start", 0, 3600);
  if (t >= s.duration) {
    std::ostringstream o;
    o << "starts at " << t << " s, not before the end of the run (duration " << s.duration << " s)";
    r.fail_at("start", o.str());
  }
  return t;
}

// a list of maps (absent or null: empty), each read by item(reader)
template <class F>
void each_entry(MapReader& r, const std::string& key, F&& item) {
  const YAML::Node list = r.take(key);
  if (!list.IsDefined() || list.IsNull()) return;
  const std::string path = r.path_of(key);
  if (!list.IsSequence()) fail(r.source(), list, path, "expected a list");
  for (size_t i = 0; i < list.size(); ++i) {
    MapReader e(r.source(), list[i], path + "[" + std::to_string(i) + "]");
    item(e);
    e.finish();
  }
}

void read_actuators(MapReader& r, const Scenario& s, ActuatorDisturbances& a) {
  const int n = static_cast<int>(s.uavs.size());
  each_entry(r, "loss_of_effectiveness", [&](MapReader& e) {
    RotorLoss l;
    l.uav = read_index(e, "uav", n, "UAV");
    if (!e.has("rotors")) e.fail_at("rotors", "required key is missing (a list of rotor indices 0 to 3)");
    const YAML::Node rotors = e.take("rotors");
    if (!rotors.IsSequence() || rotors.size() == 0) e.fail_at("rotors", "expected a non-empty list of rotor indices 0 to 3");
    const auto v = as_numbers(e.source(), rotors, e.path_of("rotors"), rotors.size(), -1e6, 1e6);
    for (size_t k = 0; k < v.size(); ++k) {
      const std::string path = e.path_of("rotors") + "[" + std::to_string(k) + "]";
      if (v[k] != std::floor(v[k]) || v[k] < 0 || v[k] > 3) {
        fail(e.source(), rotors[k], path, "rotor " + rotors[k].Scalar() + " does not exist (0 to 3)");
      }
      const int rotor = static_cast<int>(v[k]);
      for (int q : l.rotors) {
        if (q == rotor) fail(e.source(), rotors[k], path, "rotor " + std::to_string(rotor) + " is listed twice");
      }
      for (const auto& other : a.loss_of_effectiveness) {
        for (int q : other.rotors) {
          if (other.uav == l.uav && q == rotor) {
            fail(e.source(), rotors[k], path,
                 "rotor " + std::to_string(rotor) + " of UAV " + std::to_string(l.uav) +
                     " already has a loss of effectiveness");
          }
        }
      }
      l.rotors.push_back(rotor);
    }
    l.effectiveness = e.required_number("effectiveness", 0, 1);
    l.start = event_start(e, s);
    a.loss_of_effectiveness.push_back(l);
  });
  each_entry(r, "dropout", [&](MapReader& e) {
    Dropout d;
    d.uav = read_index(e, "uav", n, "UAV");
    d.start = event_start(e, s);
    d.duration = e.required_number("duration", 0, 3600);
    if (d.duration < s.physics.timestep) {
      e.fail_at("duration", "shorter than one physics timestep: the dropout could fall between two steps");
    }
    a.dropout.push_back(d);
  });
  r.finish();
}

void read_aerodynamics(MapReader& r, const Scenario& s, AeroDisturbances& a) {
  const double dt = s.physics.timestep;
  a.density = r.number("density", a.density, 0, 2000);
  a.viscosity = r.number("viscosity", a.viscosity, 0, 1);
  a.wind = r.vec3("wind", a.wind, -100, 100);
  each_entry(r, "gusts", [&](MapReader& e) {
    Gust g;
    g.start = event_start(e, s);
    g.duration = e.required_number("duration", 0, 60);
    if (g.duration < 2 * dt) e.fail_at("duration", "a gust needs at least two physics timesteps");
    if (g.start + g.duration > s.duration + 1e-9) {
      std::ostringstream o;
      o << "the gust ends at " << g.start + g.duration << " s, after the end of the run (" << s.duration << " s)";
      e.fail_at("duration", o.str());
    }
    if (!e.has("amplitude")) e.fail_at("amplitude", "required key is missing");
    g.amplitude = e.vec3("amplitude", g.amplitude, -100, 100);
    if (norm3(g.amplitude) == 0) e.fail_at("amplitude", "a gust of zero amplitude");
    a.gusts.push_back(g);
  });
  if (r.has("turbulence")) {
    MapReader t(r.source(), r.take("turbulence"), r.path_of("turbulence"));
    Turbulence& tb = a.turbulence;
    tb.enabled = true;
    for (const char* key : {"intensity", "length_scale", "airspeed"}) {
      if (!t.has(key)) t.fail_at(key, "required key is missing");
    }
    tb.intensity = vec3_or_number(t, "intensity", 0, 50);
    if (norm3(tb.intensity) == 0) t.fail_at("intensity", "all zero: omit turbulence instead");
    tb.length_scale = vec3_or_number(t, "length_scale", 0.1, 1e4);
    tb.airspeed = t.number("airspeed", 0, 0.1, 200);
    for (int k = 0; k < 3; ++k) {
      if (tb.intensity[k] > 0 && tb.length_scale[k] / tb.airspeed < dt) {
        std::ostringstream o;
        o << "correlation time length_scale / airspeed = " << tb.length_scale[k] / tb.airspeed
          << " s is shorter than the physics timestep (" << dt << " s)";
        t.fail_at("length_scale", o.str());
      }
    }
    t.finish();
  } else {
    r.take("turbulence");
  }
  // MuJoCo's wind acts only through the fluid forces
  if (a.density == 0 && a.viscosity == 0) {
    const char* why = "wind acts only through the fluid forces: set density (air: 1.2 kg/m^3) or viscosity";
    if (norm3(a.wind) > 0) r.fail_at("wind", why);
    if (!a.gusts.empty()) r.fail_at("gusts", why);
    if (a.turbulence.enabled) r.fail_at("turbulence", why);
  }
  r.finish();
}

void read_sensing(MapReader& r, const Scenario& s, SensingDisturbances& sn) {
  sn.delay = r.number("delay", sn.delay, 0, 1);
  if (sn.delay > 0 && std::lround(sn.delay / s.physics.timestep) == 0) {
    r.fail_at("delay", "shorter than half a physics timestep: it would round to no delay");
  }
  MapReader nr(r.source(), r.take("noise"), r.path_of("noise"));
  if (nr.node().IsMap()) {
    std::string names;
    for (int k = 0; k < kMeasuredStates; ++k) names += std::string(k ? ", " : "") + measured_state_name(MeasuredState(k));
    for (const auto& kv : nr.node()) {
      bool known = false;
      for (int k = 0; k < kMeasuredStates; ++k) known |= kv.first.Scalar() == measured_state_name(MeasuredState(k));
      if (!known) fail(r.source(), kv.first, nr.path_of(kv.first.Scalar()), "no such measured state (" + names + ")");
    }
  }
  for (int k = 0; k < kMeasuredStates; ++k) {
    const MeasuredState m = MeasuredState(k);
    const char* key = measured_state_name(m);
    MapReader e(r.source(), nr.take(key), nr.path_of(key));
    // rotation vectors (rad) at most pi; the tilt of a cable direction at most
    // 0.5 (s + e stays far from zero); other states within 1e3 of their unit
    const bool rotation = m == MeasuredState::load_q || m == MeasuredState::uav_q;
    const double lim = rotation ? kPi : m == MeasuredState::cable_s ? 0.5 : 1e3;
    sn.noise[k].bias = vec3_or_number(e, "bias", -lim, lim);
    sn.noise[k].sigma = vec3_or_number(e, "std", 0, lim);
    e.finish();
  }
  nr.finish();
  r.finish();
}

void read_disturbances(MapReader& r, Scenario& s) {
  Disturbances& d = s.disturbances;
  {
    MapReader a(r.source(), r.take("actuators"), r.path_of("actuators"));
    read_actuators(a, s, d.actuators);
  }
  {
    MapReader a(r.source(), r.take("aerodynamics"), r.path_of("aerodynamics"));
    read_aerodynamics(a, s, d.aerodynamics);
  }
  const bool hover = s.controller == ControllerKind::hover;
  {
    MapReader a(r.source(), r.take("sensing"), r.path_of("sensing"));
    read_sensing(a, s, d.sensing);
    bool noisy = d.sensing.delay > 0;
    for (const auto& ns : d.sensing.noise) noisy |= ns.any();
    if (hover && noisy) fail(r.source(), a.node(), a.path(), "the hover controller measures nothing: sensing would be ignored");
  }
  {
    MapReader a(r.source(), r.take("computation"), r.path_of("computation"));
    d.computation.skip_probability = a.number("skip_probability", 0, 0, 1);
    if (d.computation.skip_probability >= 1) a.fail_at("skip_probability", "must be below 1 (1 would never update the plan)");
    if (hover && d.computation.skip_probability > 0) {
      a.fail_at("skip_probability", "the hover controller has no NMPC updates to skip");
    }
    a.finish();
  }
  r.finish();
}

// initial_cable_directions: 'vertical' or one unit vector per UAV
void read_initial_directions(MapReader& top, Scenario& s) {
  const Source& src = top.source();
  if (!top.has("initial_cable_directions")) {
    top.take("initial_cable_directions");
    return;
  }
  const YAML::Node d = top.take("initial_cable_directions");
  if (d.IsScalar()) {
    if (d.Scalar() != "vertical") fail(src, d, "initial_cable_directions", "expected 'vertical' or a list of unit vectors");
  } else if (d.IsSequence()) {
    for (size_t i = 0; i < d.size(); ++i) {
      const std::string p = "initial_cable_directions[" + std::to_string(i) + "]";
      const auto v = as_numbers(src, d[i], p, 3, -1.5, 1.5);
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (std::abs(n - 1) > 1e-3) fail(src, d[i], p, "must be a unit vector");
      s.initial_cable_directions.push_back({v[0] / n, v[1] / n, v[2] / n});
    }
  } else {
    fail(src, d, "initial_cable_directions", "expected 'vertical' or a list of unit vectors");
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

// a section of the top level, read by read(MapReader&)
template <class F>
void top_section(MapReader& top, const char* key, F&& read) {
  MapReader r(top.source(), top.take(key), key);
  read(r);
}

void parse_sections(MapReader& top, Scenario& s) {
  top_section(top, "physics", [&](MapReader& r) { Reader::read_section(r, s.physics); });
  if (top.has("ground_height")) s.ground_height = top.number("ground_height", 0, -1e4, 1e4);
  else top.take("ground_height");
  top_section(top, "load", [&](MapReader& r) { s.load = read_load(r); });
  read_uavs(top, s);
  top_section(top, "cable", [&](MapReader& r) { s.cable = read_cable(r); });
  read_initial_directions(top, s);
  top_section(top, "log", [&](MapReader& r) { Reader::read_section(r, s.log); });
  Reader(top).choice({"controller", "", {}, ""}, s.controller, kControllers);
  top_section(top, "reference", [&](MapReader& r) { read_reference(r, s); });
  top_section(top, "nmpc", [&](MapReader& r) { read_nmpc(r, s); });
  // the safety limits the simulated truth is judged by (summary, margins);
  // the NMPC may plan with tighter ones in nmpc.constraints
  top_section(top, "limits", [&](MapReader& r) { Reader::read_section(r, ConstraintsSection{s.limits, false}); });
  top_section(top, "inner_loop", [&](MapReader& r) { read_inner_loop(r, s); });
  top_section(top, "disturbances", [&](MapReader& r) { read_disturbances(r, s); });
  top_section(top, "video", [&](MapReader& r) { read_video(r, s); });
}

Scenario parse(const YAML::Node& root, Source& src) {
  Scenario s;
  s.source = src.file;
  MapReader top(src, root, "");
  s.name = top.text("name", "scenario");
  if (s.name.empty() || s.name.find_first_of("/\\ ") != std::string::npos) {
    top.fail_at("name", "must be a non-empty word without slashes or spaces");
  }
  s.duration = top.number("duration", s.duration, 1e-3, 3600);
  s.seed = static_cast<unsigned>(top.integer("seed", 1, 0, 2147483647));
  parse_sections(top, s);
  top.finish();
  if (s.cable.model == CableModel::rope) check_rope(src, root, s);
  check_geometry(src, root, s);
  if (s.ground_height) {
    const double lowest = s.load.position[2] - norm3(s.load.size) / 2;
    if (lowest <= *s.ground_height) {
      fail(src, root["ground_height"], "ground_height", "the load starts at or below the floor");
    }
  }
  s.locations.file = src.file;
  s.locations.sections = src.sections;
  s.locations.overridden = src.overridden;
  return s;
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(file, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
}

Scenario load_node(YAML::Node root, const std::string& file, const std::vector<std::string>& overrides) {
  Source src{file, {}, {}};
  if (!root.IsMap()) throw ScenarioError(file, 1, 1, "", "a scenario must be a map of keys");
  for (const auto& o : overrides) apply_override(root, o, src);
  return parse(root, src);
}

}  // namespace

Scenario load_string(const std::string& yaml, const std::string& name_for_errors,
                     const std::vector<std::string>& overrides) {
  return load_node(parse_yaml(yaml, name_for_errors), name_for_errors, overrides);
}

Scenario load_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, 0, 0, "", "cannot open file");
  std::stringstream buf;
  buf << in.rdbuf();
  return load_node(parse_yaml(buf.str(), path), path, overrides);
}

}  // namespace cablesim::scenario
