// the resolved scenario as YAML: every key, defaults filled in, so that the
// scenario.yaml of a run loads back to the same scenario.
#include <yaml-cpp/yaml.h>

#include "scenarios/describe.h"

namespace cablesim::scenario {

namespace {

void emit_vec(YAML::Emitter& e, const Arr3& a) {
  e << YAML::Flow << YAML::BeginSeq << a[0] << a[1] << a[2] << YAML::EndSeq;
}

template <class A>
void emit_seq(YAML::Emitter& e, const A& a) {
  e << YAML::Flow << YAML::BeginSeq;
  for (double v : a) e << v;
  e << YAML::EndSeq;
}

// the writer of a section's description (describe.h), inside an open map
class Writer {
 public:
  explicit Writer(YAML::Emitter& e) : e_(e) {}
  void number(const Key& k, const double& x, Applies a = {}) {
    if (a.yes) e_ << YAML::Key << k.name << YAML::Value << x;
  }
  void integer(const Key& k, const int& x, Applies a = {}) {
    if (a.yes) e_ << YAML::Key << k.name << YAML::Value << x;
  }
  void flag(const Key& k, const bool& x) { e_ << YAML::Key << k.name << YAML::Value << x; }
  void word(const Key& k, const std::string& x) { e_ << YAML::Key << k.name << YAML::Value << x; }
  void vec3(const Key& k, const Arr3& x, Applies a = {}) {
    if (!a.yes) return;
    e_ << YAML::Key << k.name << YAML::Value;
    emit_seq(e_, x);
  }
  void quaternion(const Key& k, const Arr4& x) {
    e_ << YAML::Key << k.name << YAML::Value;
    emit_seq(e_, x);
  }
  template <class E, size_t N>
  void choice(const Key& k, const E& x, const Names<E, N>& names) {
    e_ << YAML::Key << k.name << YAML::Value << names(x);
  }
  void bounds(const Key& k, const BoundPair& b) {
    e_ << YAML::Key << k.name << YAML::Value;
    if (!b.enabled) e_ << false;
    else e_ << YAML::Flow << YAML::BeginSeq << b.min << b.max << YAML::EndSeq;
  }
  void bound(const Key& k, const Bound& b) {
    e_ << YAML::Key << k.name << YAML::Value;
    if (b.enabled) e_ << b.value;
    else e_ << false;
  }
  template <class T>
  void section(const char* name, const char*, T&& x) {
    e_ << YAML::Key << name << YAML::Value;
    write_section(e_, x);
  }
  template <class F>
  void compute(F&&) {}
  // a whole section as a flow map
  template <class T>
  static void write_section(YAML::Emitter& e, T&& x) {
    e << YAML::Flow << YAML::BeginMap;
    Writer v(e);
    describe(v, x);
    e << YAML::EndMap;
  }

 private:
  YAML::Emitter& e_;
};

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

void emit_uavs(YAML::Emitter& e, Scenario& s) {
  e << YAML::Key << "uavs" << YAML::Value << YAML::BeginSeq;
  for (auto u : s.uavs) Writer::write_section(e, UavSection{u, true});
  e << YAML::EndSeq;
  Writer(e).section("cable", "", s.cable);
  e << YAML::Key << "initial_cable_directions" << YAML::Value << YAML::BeginSeq;
  for (const auto& d : s.initial_cable_directions) emit_seq(e, d);
  e << YAML::EndSeq;
}

void emit_reference(YAML::Emitter& e, const ReferenceSpec& r) {
  e << YAML::Key << "reference" << YAML::Value << YAML::BeginMap << YAML::Key << "tension" << YAML::Value
    << r.tension << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : r.waypoints) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "t" << YAML::Value << w.t << YAML::Key << "position"
      << YAML::Value;
    emit_seq(e, w.position);
    e << YAML::Key << "quaternion" << YAML::Value;
    emit_seq(e, w.quaternion);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
}

// the model mismatch as given (unset fields follow the truth)
void emit_model_overrides(YAML::Emitter& e, const ModelOverrides& mo) {
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  auto opt = [&](const char* key, const std::optional<double>& v) {
    if (v) e << YAML::Key << key << YAML::Value << *v;
  };
  auto opt3 = [&](const char* key, const std::optional<Arr3>& v) {
    if (v) {
      e << YAML::Key << key << YAML::Value;
      emit_seq(e, *v);
    }
  };
  opt("load_mass", mo.load_mass);
  opt("load_mass_scale", mo.load_mass_scale);
  opt3("load_inertia", mo.load_inertia);
  opt("load_inertia_scale", mo.load_inertia_scale);
  opt3("com_offset", mo.com_offset);
  if (!mo.cable_length.empty()) {
    e << YAML::Key << "cable_length" << YAML::Value;
    emit_seq(e, mo.cable_length);
  }
  opt("cable_length_scale", mo.cable_length_scale);
  if (!mo.attach.empty()) {
    e << YAML::Key << "attach" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& a : mo.attach) emit_seq(e, a);
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

void emit_nmpc(YAML::Emitter& e, NmpcSpec n) {
  e << YAML::Key << "nmpc" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rate" << YAML::Value << n.rate << YAML::Key << "horizon" << YAML::Value << n.horizon
    << YAML::Key << "nodes" << YAML::Value << n.nodes << YAML::Key << "delay" << YAML::Value;
  if (n.delay_measured) e << "measured";
  else e << n.delay;
  Writer v(e);
  v.section("weights", "", n.weights);
  v.section("constraints", "", ConstraintsSection{n.constraints, true});
  v.section("slack", "", n.slack);
  v.section("solver", "", n.solver);
  v.section("integral", "", n.integral);
  emit_model_overrides(e, n.model);
  e << YAML::EndMap;
}

}  // namespace

std::string to_yaml(const Scenario& scenario) {
  Scenario s = scenario;  // the writer visits the descriptions, which take mutable structs
  YAML::Emitter e;
  e.SetDoublePrecision(12);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "duration" << YAML::Value << s.duration;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  Writer v(e);
  v.section("physics", "", s.physics);
  if (s.ground_height) e << YAML::Key << "ground_height" << YAML::Value << *s.ground_height;
  e << YAML::Key << "load" << YAML::Value << YAML::BeginMap;
  describe(v, s.load);
  e << YAML::EndMap;
  emit_uavs(e, s);
  v.section("log", "", s.log);
  v.choice({"controller", "", {}, ""}, s.controller, kControllers);
  emit_reference(e, s.reference);
  emit_nmpc(e, s.nmpc);
  v.section("limits", "", ConstraintsSection{s.limits, false});
  v.section("inner_loop", "", s.inner_loop);
  emit_disturbances(e, s.disturbances);
  v.section("video", "", s.video);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace cablesim::scenario
