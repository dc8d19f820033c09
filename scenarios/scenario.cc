#include "scenarios/scenario.h"

#include <Eigen/Cholesky>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/so3.h"
#include "scenarios/yaml_reader.h"

namespace cablesim::scenario {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

double norm3(const Arr3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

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

void read_uav_fields(MapReader& r, UavSpec& u) {
  u.mass = r.number("mass", u.mass, 0.05, 100);
  u.inertia = r.vec3("inertia", u.inertia, 1e-6, 100);
  u.arm_length = r.number("arm_length", u.arm_length, 0.02, 5);
  u.rotor_max_thrust = r.number("rotor_max_thrust", u.rotor_max_thrust, 0.1, 1e4);
  u.rotor_time_constant = r.number("rotor_time_constant", u.rotor_time_constant, 0, 1);
  u.yaw_moment_coefficient = r.number("yaw_moment_coefficient", u.yaw_moment_coefficient, 0, 1);
  u.heading = r.number("heading", u.heading, -2 * kPi, 2 * kPi);
  // triangle inequality on principal moments: a physical rigid body
  const auto& j = u.inertia;
  if (j[0] + j[1] < j[2] || j[1] + j[2] < j[0] || j[0] + j[2] < j[1]) {
    r.fail_at("inertia", "principal moments violate the triangle inequality");
  }
}

LoadSpec read_load(MapReader& r) {
  LoadSpec l;
  l.mass = r.number("mass", l.mass, 0.01, 1e4);
  {
    MapReader s(r.source(), r.take("shape"), r.path_of("shape"));
    const std::string type = s.choice("type", "box", {"box", "cylinder", "sphere"});
    l.shape = type == "box" ? LoadShape::box : type == "cylinder" ? LoadShape::cylinder : LoadShape::sphere;
    l.size = s.vec3("size", l.size, 1e-3, 100);
    if (l.shape == LoadShape::cylinder && l.size[0] != l.size[1]) {
      s.fail_at("size", "a cylinder needs size [diameter, diameter, height]");
    }
    if (l.shape == LoadShape::sphere && (l.size[0] != l.size[1] || l.size[0] != l.size[2])) {
      s.fail_at("size", "a sphere needs size [diameter, diameter, diameter]");
    }
    s.finish();
  }
  // default inertia of a solid body of that shape
  const double m = l.mass, x = l.size[0], y = l.size[1], z = l.size[2];
  Arr3 def{};
  if (l.shape == LoadShape::box) {
    def = {m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12};
  } else if (l.shape == LoadShape::cylinder) {
    const double rr = x * x / 4;
    def = {m * (3 * rr + z * z) / 12, m * (3 * rr + z * z) / 12, m * rr / 2};
  } else {
    def = {0.1 * m * x * x, 0.1 * m * x * x, 0.1 * m * x * x};
  }
  l.inertia = r.vec3("inertia", def, 1e-6, 1e5);
  check_triangle(r, "inertia", l.inertia);
  l.com_offset = r.vec3("com_offset", l.com_offset, -50, 50);
  l.position = r.vec3("position", l.position, -1e4, 1e4);
  l.quaternion = unit_quaternion(r, "quaternion", l.quaternion);
  r.finish();
  return l;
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

Arr3 rotate(const Arr4& q, const Arr3& v) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {(1 - 2 * (y * y + z * z)) * v[0] + 2 * (x * y - w * z) * v[1] + 2 * (x * z + w * y) * v[2],
          2 * (x * y + w * z) * v[0] + (1 - 2 * (x * x + z * z)) * v[1] + 2 * (y * z - w * x) * v[2],
          2 * (x * z - w * y) * v[0] + 2 * (y * z + w * x) * v[1] + (1 - 2 * (x * x + y * y)) * v[2]};
}

Arr3 rotate_inverse(const Arr4& q, const Arr3& v) { return rotate({q[0], -q[1], -q[2], -q[3]}, v); }

void read_uavs(MapReader& top, Scenario& s) {
  // defaults shared by every UAV
  UavSpec defaults;
  {
    MapReader r(top.source(), top.take("uav"), "uav");
    read_uav_fields(r, defaults);
    defaults.cable_length = r.number("cable_length", defaults.cable_length, 0.05, 100);
    r.finish();
  }
  if (!top.has("uavs")) top.fail_at("uavs", "required key is missing (a list of 2 to 10 UAVs, or {ring: ...})");
  const YAML::Node list = top.take("uavs");
  const Source& src = top.source();
  if (list.IsMap()) {
    MapReader outer(src, list, "uavs");
    if (!outer.has("ring")) outer.fail_at("ring", "expected a list of UAVs or {ring: {count, radius, cable_length}}");
    MapReader ring(src, outer.take("ring"), "uavs.ring");
    const int count = ring.integer("count", 4, 2, 10);
    const double radius = ring.required_number("radius", 0.0, 100);
    const double length = ring.number("cable_length", defaults.cable_length, 0.05, 100);
    const double height = ring.number("height", 0.0, -100, 100);
    const double offset = ring.number("angle_offset", 180.0 / count, -360, 360) * kPi / 180;
    ring.finish();
    outer.finish();
    for (int i = 0; i < count; ++i) {
      UavSpec u = defaults;
      const double a = offset + 2 * kPi * i / count;
      u.attach = {radius * std::cos(a), radius * std::sin(a), height};
      u.cable_length = length;
      s.uavs.push_back(u);
    }
    return;
  }
  if (!list.IsSequence()) fail(src, list, "uavs", "expected a list of UAVs or {ring: ...}");
  if (list.size() < 2 || list.size() > 10) {
    fail(src, list, "uavs", "needs 2 to 10 UAVs, got " + std::to_string(list.size()));
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string path = "uavs[" + std::to_string(i) + "]";
    MapReader r(src, list[i], path);
    UavSpec u = defaults;
    read_uav_fields(r, u);
    if (!r.has("attach")) r.fail_at("attach", "required key is missing");
    u.attach = r.vec3("attach", u.attach, -100, 100);
    u.cable_length = r.number("cable_length", defaults.cable_length, 0.05, 100);
    r.finish();
    s.uavs.push_back(u);
  }
}

CableSpec read_cable(MapReader& r) {
  CableSpec c;
  const std::string model = r.choice("model", "rigid", {"rigid", "elastic", "rope"});
  c.model = model == "rigid" ? CableModel::rigid : model == "elastic" ? CableModel::elastic : CableModel::rope;
  const bool springy = c.model != CableModel::rigid;
  if (!springy && (r.has("stiffness") || r.has("damping"))) {
    r.fail_at(r.has("stiffness") ? "stiffness" : "damping", "only elastic and rope cables take stiffness and damping");
  }
  if (c.model != CableModel::rope && (r.has("mass") || r.has("segments"))) {
    r.fail_at(r.has("mass") ? "mass" : "segments", "only rope cables take mass and segments");
  }
  c.stiffness = r.number("stiffness", c.stiffness, 1.0, 1e8);
  c.damping = r.number("damping", c.damping, 0.0, 1e6);
  c.mass = r.number("mass", c.mass, 0.0, 100);
  c.segments = r.integer("segments", c.segments, 2, 50);
  if (c.model == CableModel::rope && c.mass <= 0) r.fail_at("mass", "a rope needs a positive mass per cable");
  r.finish();
  return c;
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

// a params struct's own validation, reported at its section
template <class F>
void validated(MapReader& r, F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    fail(r.source(), r.node(), r.path(), e.what());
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

// the constraint keys shared by nmpc.constraints and limits (planning: also
// those only the NMPC plans with, cable_jerk_max and state_free_time)
void read_constraints(MapReader& c, nmpc::ConstraintParams& k, bool planning) {
  k.tension.enabled = constraint_on(c, "tension");
  read_bounds(c, "tension", k.tension.min, k.tension.max, 1e5);
  k.thrust.enabled = constraint_on(c, "thrust");
  read_bounds(c, "thrust", k.thrust.min, k.thrust.max, 1e5);
  k.cable_z.enabled = constraint_on(c, "s_z_max");
  k.cable_z.s_z_max = c.number("s_z_max", k.cable_z.s_z_max, -1, 1);
  k.sigma.enabled = constraint_on(c, "sigma_max");
  k.sigma.sigma_max = c.number("sigma_max", k.sigma.sigma_max, -1e5, 1e5);
  k.distance.enabled = constraint_on(c, "min_distance");
  k.distance.min_distance = c.number("min_distance", k.distance.min_distance, 0, 100);
  if (planning) {
    k.cable_jerk.enabled = constraint_on(c, "cable_jerk_max");
    k.cable_jerk.max = c.number("cable_jerk_max", k.cable_jerk.max, 0, 1e6);
    k.state_free_time = c.number("state_free_time", k.state_free_time, 0, 100);
  }
}

void read_nmpc(MapReader& r, Scenario& s) {
  NmpcSpec& spec = s.nmpc;
  nmpc::NmpcParams& p = spec.params;
  spec.rate = r.number("rate", spec.rate, 0.1, 10000);
  if (r.has("delay") && r.node()["delay"].IsScalar() && r.node()["delay"].Scalar() == "measured") {
    r.take("delay");
    spec.delay_measured = true;
  } else {
    spec.delay = r.number("delay", 0.0, 0.0, 10.0);
  }
  p.horizon = r.number("horizon", p.horizon, 0.01, 60);
  p.nodes = r.integer("nodes", p.nodes, 1, 200);
  {
    MapReader w(r.source(), r.take("weights"), r.path_of("weights"));
    auto& q = p.weights;
    q.p = w.number("p", q.p, 0, 1e8);
    q.v = w.number("v", q.v, 0, 1e8);
    q.q = w.number("q", q.q, 0, 1e8);
    q.w = w.number("w", q.w, 0, 1e8);
    q.s = w.number("s", q.s, 0, 1e8);
    q.r = w.number("r", q.r, 0, 1e8);
    q.rdot = w.number("rdot", q.rdot, 0, 1e8);
    q.c = w.number("c", q.c, 1e-9, 1e8);
    q.t = w.number("t", q.t, 1e-9, 1e8);
    w.finish();
  }
  {
    MapReader c(r.source(), r.take("constraints"), r.path_of("constraints"));
    read_constraints(c, p.constraints, true);
    c.finish();
  }
  {
    MapReader sl(r.source(), r.take("slack"), r.path_of("slack"));
    nmpc::SlackPenalty pen;
    pen.l1 = sl.number("l1", pen.l1, 0, 1e9);
    pen.quadratic = sl.number("quadratic", pen.quadratic, 0, 1e9);
    sl.finish();
    auto& k = p.constraints;
    k.thrust.slack = k.distance.slack = k.cable_z.slack = k.sigma.slack = k.tension.slack = k.cable_jerk.slack = pen;
  }
  {
    MapReader so(r.source(), r.take("solver"), r.path_of("solver"));
    auto& o = p.solver;
    const std::string mode = so.choice("mode", "rti", {"rti", "rti_qp", "sqp"});
    o.mode = mode == "rti" ? nmpc::SolverMode::rti : mode == "rti_qp" ? nmpc::SolverMode::rti_qp : nmpc::SolverMode::sqp;
    o.max_iterations = so.integer("max_iterations", o.max_iterations, 1, 1000);
    o.tol_kkt = so.number("tol_kkt", o.tol_kkt, 1e-14, 1);
    o.rk4_substeps = so.integer("rk4_substeps", o.rk4_substeps, 1, 20);
    o.qp_max_iterations = so.integer("qp_max_iterations", o.qp_max_iterations, 1, 1000);
    o.qp_tol = so.number("qp_tol", o.qp_tol, 1e-14, 1);
    o.qp_warm_start = so.boolean("qp_warm_start", o.qp_warm_start);
    o.fallback_steps = so.integer("fallback_steps", o.fallback_steps, 0, 1000);
    o.barrier_min = so.number("barrier_min", o.barrier_min, 1e-12, 1e3);
    o.restart_step = so.number("restart_step", o.restart_step, 0, 1);
    o.newton_steps = so.integer("newton_steps", o.newton_steps, 1, 100);
    o.restart_floor = so.number("restart_floor", o.restart_floor, 0, 100);
    so.finish();
  }
  {
    MapReader ir(r.source(), r.take("integral"), r.path_of("integral"));
    auto& ia = spec.integral;
    ia.gain = ir.number("gain", ia.gain, 0, 100);
    ia.radius = ir.number("radius", ia.radius, 1e-3, 1e3);
    ia.limit = ir.number("limit", ia.limit, 0, 1e3);
    ir.finish();
  }
  // the NMPC's model: the simulated truth, with the mismatch of nmpc.model
  {
    MapReader mr(r.source(), r.take("model"), r.path_of("model"));
    read_model_overrides(mr, s);
  }
  const ModelOverrides& o = spec.model;
  auto& m = p.model;
  m.load_mass = o.load_mass ? *o.load_mass : s.load.mass * o.load_mass_scale.value_or(1.0);
  Arr3 j = s.load.inertia;
  for (double& c : j) c *= o.load_inertia_scale.value_or(1.0);
  if (o.load_inertia) j = *o.load_inertia;
  m.load_inertia = Vec3(j[0], j[1], j[2]).asDiagonal();
  spec.com_offset = o.com_offset.value_or(s.load.com_offset);
  spec.attach.clear();
  m.attach.clear();
  m.cable_length.clear();
  m.uav_mass.clear();
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    const auto& u = s.uavs[i];
    const Arr3 a = o.attach.empty() ? u.attach : o.attach[i];
    spec.attach.push_back(a);
    m.attach.emplace_back(a[0] - spec.com_offset[0], a[1] - spec.com_offset[1], a[2] - spec.com_offset[2]);
    m.cable_length.push_back(o.cable_length.empty() ? u.cable_length * o.cable_length_scale.value_or(1.0)
                                                    : o.cable_length[i]);
    m.uav_mass.push_back(u.mass);
  }
  validated(r, [&] { p.validate(); });
  r.finish();
}

void read_inner_loop(MapReader& r, Scenario& s) {
  InnerLoopSpec& il = s.inner_loop;
  il.mode = r.choice("mode", "attitude", {"position", "attitude"}) == "position" ? controller::Mode::position
                                                                                 : controller::Mode::attitude;
  il.rate = r.number("rate", il.rate, 1, 100000);
  il.max_tilt = r.number("max_tilt", il.max_tilt, 1, 89);
  MapReader g(r.source(), r.take("gains"), r.path_of("gains"));
  il.gains.kx = g.number("kx", il.gains.kx, 0, 1e6);
  il.gains.kv = g.number("kv", il.gains.kv, 0, 1e6);
  il.gains.kR = g.number("kR", il.gains.kR, 0, 1e6);
  il.gains.kw = g.number("kw", il.gains.kw, 0, 1e6);
  g.finish();
  if (1.0 / il.rate < s.physics.timestep * (1 - 1e-9)) {
    r.fail_at("rate", "faster than the physics (1 / physics.timestep)");
  }
  // the controller's own checks, for every UAV it will fly
  for (const auto& u : s.uavs) {
    controller::Params p;
    p.mode = il.mode;
    p.rate = il.rate;
    p.gains = il.gains;
    p.max_tilt = il.max_tilt * kPi / 180;
    p.vehicle = {u.mass, Vec3(u.inertia[0], u.inertia[1], u.inertia[2]), u.arm_length, u.rotor_max_thrust,
                 u.yaw_moment_coefficient};
    validated(r, [&] { p.validate(); });
  }
  r.finish();
}

void read_video(MapReader& r, Scenario& s) {
  render::VideoOptions& v = s.video;
  v.enabled = r.boolean("enabled", v.enabled);
  v.width = r.integer("width", v.width, 16, 7680);
  v.height = r.integer("height", v.height, 16, 4320);
  v.fps = r.integer("fps", v.fps, 1, 240);
  const std::string cam = r.choice("camera", "follow", {"follow", "fixed", "top", "side"});
  v.camera = render::camera_mode_from_string(cam);
  v.azimuth = r.number("azimuth", v.azimuth, -360, 360);
  v.elevation = r.number("elevation", v.elevation, -90, 90);
  if (v.camera != render::CameraMode::fixed && (r.has("position") || r.has("lookat"))) {
    r.fail_at(r.has("position") ? "position" : "lookat", "only the fixed camera takes position and lookat");
  }
  v.fixed_position = r.vec3("position", v.fixed_position, -1e4, 1e4);
  v.fixed_lookat = r.vec3("lookat", v.fixed_lookat, -1e4, 1e4);
  v.samples = r.integer("samples", v.samples, 0, 16);
  v.shadows = r.boolean("shadows", v.shadows);
  v.crf = r.integer("crf", v.crf, 0, 51);
  v.preset = r.text("preset", v.preset);
  validated(r, [&] { v.validate(); });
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
  {
    MapReader r(src, top.take("physics"), "physics");
    s.physics.timestep = r.number("timestep", s.physics.timestep, 1e-5, 0.01);
    const std::string in = r.choice("integrator", "RK4", {"Euler", "RK4", "implicit"});
    s.physics.integrator = in == "Euler" ? Integrator::euler : in == "RK4" ? Integrator::rk4 : Integrator::implicit;
    r.finish();
  }
  if (top.has("ground_height")) s.ground_height = top.number("ground_height", 0, -1e4, 1e4);
  else top.take("ground_height");
  {
    MapReader r(src, top.take("load"), "load");
    s.load = read_load(r);
  }
  read_uavs(top, s);
  {
    MapReader r(src, top.take("cable"), "cable");
    s.cable = read_cable(r);
  }
  if (top.has("initial_cable_directions")) {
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
  } else {
    top.take("initial_cable_directions");
  }
  {
    MapReader r(src, top.take("log"), "log");
    s.log.rate = r.number("rate", s.log.rate, 1, 10000);
    r.finish();
  }
  s.controller = top.choice("controller", "nmpc", {"nmpc", "hover"}) == "nmpc" ? ControllerKind::nmpc
                                                                            : ControllerKind::hover;
  {
    MapReader r(src, top.take("reference"), "reference");
    read_reference(r, s);
  }
  {
    MapReader r(src, top.take("nmpc"), "nmpc");
    read_nmpc(r, s);
  }
  {
    // the safety limits the simulated truth is judged by (summary, margins);
    // the NMPC may plan with tighter ones in nmpc.constraints
    MapReader r(src, top.take("limits"), "limits");
    read_constraints(r, s.limits, false);
    validated(r, [&] { s.limits.validate(); });
    r.finish();
  }
  {
    MapReader r(src, top.take("inner_loop"), "inner_loop");
    read_inner_loop(r, s);
  }
  {
    MapReader r(src, top.take("disturbances"), "disturbances");
    read_disturbances(r, s);
  }
  {
    MapReader r(src, top.take("video"), "video");
    read_video(r, s);
  }
  top.finish();
  if (s.cable.model == CableModel::rope) {
    // the stretch mode between two segments (reduced mass m/2) must be resolved
    // by the step, for its spring and (explicit integrators) for its damper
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
  check_geometry(src, root, s);
  if (s.ground_height) {
    const double lowest = s.load.position[2] - norm3(s.load.size) / 2;
    if (lowest <= *s.ground_height) {
      fail(src, root["ground_height"], "ground_height", "the load starts at or below the floor");
    }
  }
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
  Source src{file, {}};
  if (!root.IsMap()) throw ScenarioError(file, 1, 1, "", "a scenario must be a map of keys");
  for (const auto& o : overrides) apply_override(root, o, src);
  return parse(root, src);
}

}  // namespace

bool ModelOverrides::any() const {
  return load_mass || load_mass_scale || load_inertia || load_inertia_scale || com_offset || !cable_length.empty() ||
         cable_length_scale || !attach.empty();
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

namespace {

void emit_vec(YAML::Emitter& e, const Arr3& a) {
  e << YAML::Flow << YAML::BeginSeq << a[0] << a[1] << a[2] << YAML::EndSeq;
}

// every disturbance, its defaults filled in (noise only where it is on)
void emit_disturbances(YAML::Emitter& e, const Disturbances& d) {
  e << YAML::Key << "disturbances" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "actuators" << YAML::Value << YAML::BeginMap;
  // lists in flow style, so that an empty one reads []
  e << YAML::Key << "loss_of_effectiveness" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& l : d.actuators.loss_of_effectiveness) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "uav" << YAML::Value << l.uav << YAML::Key << "rotors"
      << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int r : l.rotors) e << r;
    e << YAML::EndSeq << YAML::Key << "effectiveness" << YAML::Value << l.effectiveness << YAML::Key << "start"
      << YAML::Value << l.start << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "dropout" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& o : d.actuators.dropout) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "uav" << YAML::Value << o.uav << YAML::Key << "start"
      << YAML::Value << o.start << YAML::Key << "duration" << YAML::Value << o.duration << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  const auto& a = d.aerodynamics;
  e << YAML::Key << "aerodynamics" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "density" << YAML::Value << a.density << YAML::Key << "viscosity" << YAML::Value << a.viscosity
    << YAML::Key << "wind" << YAML::Value;
  emit_vec(e, a.wind);
  e << YAML::Key << "gusts" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& g : a.gusts) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "start" << YAML::Value << g.start << YAML::Key << "duration"
      << YAML::Value << g.duration << YAML::Key << "amplitude" << YAML::Value;
    emit_vec(e, g.amplitude);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  if (a.turbulence.enabled) {
    e << YAML::Key << "turbulence" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "intensity"
      << YAML::Value;
    emit_vec(e, a.turbulence.intensity);
    e << YAML::Key << "length_scale" << YAML::Value;
    emit_vec(e, a.turbulence.length_scale);
    e << YAML::Key << "airspeed" << YAML::Value << a.turbulence.airspeed << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "sensing" << YAML::Value << YAML::BeginMap << YAML::Key << "delay" << YAML::Value
    << d.sensing.delay << YAML::Key << "noise" << YAML::Value;
  bool noisy = false;
  for (const auto& n : d.sensing.noise) noisy |= n.any();
  if (!noisy) e << YAML::Flow;
  e << YAML::BeginMap;
  for (int k = 0; k < kMeasuredStates; ++k) {
    const NoiseSpec& n = d.sensing.noise[k];
    if (!n.any()) continue;
    e << YAML::Key << measured_state_name(MeasuredState(k)) << YAML::Value << YAML::Flow << YAML::BeginMap
      << YAML::Key << "bias" << YAML::Value;
    emit_vec(e, n.bias);
    e << YAML::Key << "std" << YAML::Value;
    emit_vec(e, n.sigma);
    e << YAML::EndMap;
  }
  e << YAML::EndMap << YAML::EndMap;
  e << YAML::Key << "computation" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "skip_probability"
    << YAML::Value << d.computation.skip_probability << YAML::EndMap;
  e << YAML::EndMap;
}

// the constraint keys of nmpc.constraints and limits, inside an open map
void emit_constraints(YAML::Emitter& e, const nmpc::ConstraintParams& k, bool planning) {
  auto bounds = [&](const char* key, bool on, double lo, double hi) {
    e << YAML::Key << key << YAML::Value;
    if (!on) {
      e << false;
      return;
    }
    e << YAML::Flow << YAML::BeginSeq << lo << hi << YAML::EndSeq;
  };
  auto value = [&](const char* key, bool on, double v) {
    e << YAML::Key << key << YAML::Value;
    if (on) e << v;
    else e << false;
  };
  bounds("tension", k.tension.enabled, k.tension.min, k.tension.max);
  bounds("thrust", k.thrust.enabled, k.thrust.min, k.thrust.max);
  value("s_z_max", k.cable_z.enabled, k.cable_z.s_z_max);
  value("sigma_max", k.sigma.enabled, k.sigma.sigma_max);
  value("min_distance", k.distance.enabled, k.distance.min_distance);
  if (planning) {
    value("cable_jerk_max", k.cable_jerk.enabled, k.cable_jerk.max);
    e << YAML::Key << "state_free_time" << YAML::Value << k.state_free_time;
  }
}

}  // namespace

std::string to_yaml(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(12);
  auto seq = [&](auto const& a) {
    e << YAML::Flow << YAML::BeginSeq;
    for (double v : a) e << v;
    e << YAML::EndSeq;
  };
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "duration" << YAML::Value << s.duration;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  e << YAML::Key << "physics" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "timestep"
    << YAML::Value << s.physics.timestep << YAML::Key << "integrator" << YAML::Value
    << (s.physics.integrator == Integrator::euler ? "Euler" : s.physics.integrator == Integrator::rk4 ? "RK4" : "implicit")
    << YAML::EndMap;
  if (s.ground_height) e << YAML::Key << "ground_height" << YAML::Value << *s.ground_height;
  e << YAML::Key << "load" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "mass" << YAML::Value << s.load.mass;
  e << YAML::Key << "shape" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value
    << (s.load.shape == LoadShape::box ? "box" : s.load.shape == LoadShape::cylinder ? "cylinder" : "sphere")
    << YAML::Key << "size" << YAML::Value;
  seq(s.load.size);
  e << YAML::EndMap;
  e << YAML::Key << "inertia" << YAML::Value;
  seq(s.load.inertia);
  e << YAML::Key << "com_offset" << YAML::Value;
  seq(s.load.com_offset);
  e << YAML::Key << "position" << YAML::Value;
  seq(s.load.position);
  e << YAML::Key << "quaternion" << YAML::Value;
  seq(s.load.quaternion);
  e << YAML::EndMap;
  e << YAML::Key << "uavs" << YAML::Value << YAML::BeginSeq;
  for (const auto& u : s.uavs) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "mass" << YAML::Value << u.mass << YAML::Key << "inertia" << YAML::Value;
    seq(u.inertia);
    e << YAML::Key << "arm_length" << YAML::Value << u.arm_length << YAML::Key << "rotor_max_thrust"
      << YAML::Value << u.rotor_max_thrust << YAML::Key << "rotor_time_constant" << YAML::Value
      << u.rotor_time_constant << YAML::Key << "yaw_moment_coefficient" << YAML::Value
      << u.yaw_moment_coefficient << YAML::Key << "heading" << YAML::Value << u.heading << YAML::Key << "attach"
      << YAML::Value;
    seq(u.attach);
    e << YAML::Key << "cable_length" << YAML::Value << u.cable_length << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "cable" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "model" << YAML::Value
    << (s.cable.model == CableModel::rigid ? "rigid" : s.cable.model == CableModel::elastic ? "elastic" : "rope");
  if (s.cable.model != CableModel::rigid) {
    e << YAML::Key << "stiffness" << YAML::Value << s.cable.stiffness << YAML::Key << "damping" << YAML::Value
      << s.cable.damping;
  }
  if (s.cable.model == CableModel::rope) {
    e << YAML::Key << "mass" << YAML::Value << s.cable.mass << YAML::Key << "segments" << YAML::Value
      << s.cable.segments;
  }
  e << YAML::EndMap;
  e << YAML::Key << "initial_cable_directions" << YAML::Value << YAML::BeginSeq;
  for (const auto& d : s.initial_cable_directions) seq(d);
  e << YAML::EndSeq;
  e << YAML::Key << "log" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "rate" << YAML::Value
    << s.log.rate << YAML::EndMap;
  e << YAML::Key << "controller" << YAML::Value << (s.controller == ControllerKind::nmpc ? "nmpc" : "hover");
  e << YAML::Key << "reference" << YAML::Value << YAML::BeginMap << YAML::Key << "tension" << YAML::Value
    << s.reference.tension << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : s.reference.waypoints) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "t" << YAML::Value << w.t << YAML::Key << "position"
      << YAML::Value;
    seq(w.position);
    e << YAML::Key << "quaternion" << YAML::Value;
    seq(w.quaternion);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  const auto& np = s.nmpc.params;
  const auto& k = np.constraints;
  e << YAML::Key << "nmpc" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rate" << YAML::Value << s.nmpc.rate << YAML::Key << "horizon" << YAML::Value << np.horizon
    << YAML::Key << "nodes" << YAML::Value << np.nodes << YAML::Key << "delay" << YAML::Value;
  if (s.nmpc.delay_measured) e << "measured";
  else e << s.nmpc.delay;
  const auto& w = np.weights;
  e << YAML::Key << "weights" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "p" << YAML::Value
    << w.p << YAML::Key << "v" << YAML::Value << w.v << YAML::Key << "q" << YAML::Value << w.q << YAML::Key << "w"
    << YAML::Value << w.w << YAML::Key << "s" << YAML::Value << w.s << YAML::Key << "r" << YAML::Value << w.r
    << YAML::Key << "rdot" << YAML::Value << w.rdot << YAML::Key << "c" << YAML::Value << w.c << YAML::Key << "t"
    << YAML::Value << w.t << YAML::EndMap;
  e << YAML::Key << "constraints" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emit_constraints(e, k, true);
  e << YAML::EndMap;
  e << YAML::Key << "slack" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "l1" << YAML::Value
    << k.tension.slack.l1 << YAML::Key << "quadratic" << YAML::Value << k.tension.slack.quadratic << YAML::EndMap;
  const auto& o = np.solver;
  e << YAML::Key << "solver" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "mode" << YAML::Value
    << nmpc::to_string(o.mode) << YAML::Key << "max_iterations" << YAML::Value
    << o.max_iterations << YAML::Key << "tol_kkt" << YAML::Value << o.tol_kkt << YAML::Key << "rk4_substeps"
    << YAML::Value << o.rk4_substeps << YAML::Key << "qp_max_iterations" << YAML::Value << o.qp_max_iterations
    << YAML::Key << "qp_tol" << YAML::Value << o.qp_tol << YAML::Key << "qp_warm_start" << YAML::Value
    << o.qp_warm_start << YAML::Key << "fallback_steps" << YAML::Value << o.fallback_steps << YAML::Key
    << "barrier_min" << YAML::Value << o.barrier_min << YAML::Key << "restart_step" << YAML::Value
    << o.restart_step << YAML::Key << "newton_steps" << YAML::Value << o.newton_steps << YAML::Key
    << "restart_floor" << YAML::Value << o.restart_floor << YAML::EndMap;
  const auto& ia = s.nmpc.integral;
  e << YAML::Key << "integral" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "gain" << YAML::Value
    << ia.gain << YAML::Key << "radius" << YAML::Value << ia.radius << YAML::Key << "limit" << YAML::Value
    << ia.limit << YAML::EndMap;
  // the model mismatch as given (unset fields follow the truth)
  const auto& mo = s.nmpc.model;
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  auto opt = [&](const char* key, const std::optional<double>& v) {
    if (v) e << YAML::Key << key << YAML::Value << *v;
  };
  opt("load_mass", mo.load_mass);
  opt("load_mass_scale", mo.load_mass_scale);
  if (mo.load_inertia) {
    e << YAML::Key << "load_inertia" << YAML::Value;
    seq(*mo.load_inertia);
  }
  opt("load_inertia_scale", mo.load_inertia_scale);
  if (mo.com_offset) {
    e << YAML::Key << "com_offset" << YAML::Value;
    seq(*mo.com_offset);
  }
  if (!mo.cable_length.empty()) {
    e << YAML::Key << "cable_length" << YAML::Value;
    seq(mo.cable_length);
  }
  opt("cable_length_scale", mo.cable_length_scale);
  if (!mo.attach.empty()) {
    e << YAML::Key << "attach" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& a : mo.attach) seq(a);
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  e << YAML::EndMap;
  e << YAML::Key << "limits" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emit_constraints(e, s.limits, false);
  e << YAML::EndMap;
  const auto& il = s.inner_loop;
  e << YAML::Key << "inner_loop" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "mode"
    << YAML::Value << controller::to_string(il.mode) << YAML::Key << "rate" << YAML::Value << il.rate << YAML::Key
    << "gains" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "kx" << YAML::Value << il.gains.kx
    << YAML::Key << "kv" << YAML::Value << il.gains.kv << YAML::Key << "kR" << YAML::Value << il.gains.kR
    << YAML::Key << "kw" << YAML::Value << il.gains.kw << YAML::EndMap << YAML::Key << "max_tilt" << YAML::Value
    << il.max_tilt << YAML::EndMap;
  emit_disturbances(e, s.disturbances);
  const auto& v = s.video;
  e << YAML::Key << "video" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "enabled" << YAML::Value
    << v.enabled << YAML::Key << "width" << YAML::Value << v.width << YAML::Key << "height" << YAML::Value
    << v.height << YAML::Key << "fps" << YAML::Value << v.fps << YAML::Key << "camera" << YAML::Value
    << render::to_string(v.camera) << YAML::Key << "azimuth" << YAML::Value << v.azimuth << YAML::Key
    << "elevation" << YAML::Value << v.elevation;
  if (v.camera == render::CameraMode::fixed) {
    e << YAML::Key << "position" << YAML::Value;
    seq(v.fixed_position);
    e << YAML::Key << "lookat" << YAML::Value;
    seq(v.fixed_lookat);
  }
  e << YAML::Key << "samples" << YAML::Value << v.samples << YAML::Key << "shadows" << YAML::Value << v.shadows
    << YAML::Key << "crf" << YAML::Value << v.crf
    << YAML::Key << "preset" << YAML::Value << v.preset << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace cablesim::scenario
