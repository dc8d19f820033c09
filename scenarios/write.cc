// the resolved scenario as YAML: every key, defaults filled in, so that the
// scenario.yaml of a run loads back to the same scenario.
#include <yaml-cpp/yaml.h>

#include <charconv>

#include "scenarios/describe.h"

namespace cablesim::scenario {

namespace {

// a number in its shortest form that reads back to the same double
struct Num {
  double v;
};
YAML::Emitter& operator<<(YAML::Emitter& e, Num n) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, n.v);
  return e << std::string(buf, r.ptr);
}

template <class A>
void emit_seq(YAML::Emitter& e, const A& a) {
  e << YAML::Flow << YAML::BeginSeq;
  for (double v : a) e << Num{v};
  e << YAML::EndSeq;
}

// ---- the keys of irregular form (describe.h: custom)

void write_field(YAML::Emitter& e, const Key& k, DelayField f) {
  e << YAML::Key << k.name << YAML::Value;
  if (f.n.delay_measured) e << "measured";
  else e << Num{f.n.delay};
}

void write_field(YAML::Emitter& e, const Key& k, RotorsField f) {
  e << YAML::Key << k.name << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int r : f.rotors) e << r;
  e << YAML::EndSeq;
}

// noise only where it is on
void write_field(YAML::Emitter& e, const Key& k, NoiseField f) {
  e << YAML::Key << k.name << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (int i = 0; i < kMeasuredStates; ++i) {
    const NoiseSpec& n = f.noise[i];
    if (!n.any()) continue;
    e << YAML::Key << measured_state_name(MeasuredState(i)) << YAML::Value << YAML::Flow << YAML::BeginMap
      << YAML::Key << "bias" << YAML::Value;
    emit_seq(e, n.bias);
    e << YAML::Key << "std" << YAML::Value;
    emit_seq(e, n.sigma);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
}

void write_field(YAML::Emitter& e, const Key& k, SeedField f);
void write_field(YAML::Emitter& e, const Key& k, UavsField f);
void write_field(YAML::Emitter& e, const Key& k, DirectionsField f);
void write_field(YAML::Emitter& e, const Key& k, ReferenceField f);
void write_field(YAML::Emitter& e, const Key& k, ControllerField f);

// the writer of a section's description (describe.h), inside an open map
class Writer {
 public:

  void number(const Key& k, const double& x, Applies a = {}) {
    if (a.yes) e_ << YAML::Key << k.name << YAML::Value << Num{x};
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
  void spread(const Key& k, const Arr3& x) { vec3(k, x); }
  void quaternion(const Key& k, const Arr4& x) {
    e_ << YAML::Key << k.name << YAML::Value;
    emit_seq(e_, x);
  }
  // unset optional values and empty per-UAV lists are left out
  void optional(const Key& k, const std::optional<double>& x) {
    if (x) e_ << YAML::Key << k.name << YAML::Value << Num{*x};
  }
  void optional(const Key& k, const std::optional<Arr3>& x) {
    if (x) vec3(k, *x);
  }
  void per_uav(const Key& k, const std::vector<double>& x, size_t) {
    if (x.empty()) return;
    e_ << YAML::Key << k.name << YAML::Value;
    emit_seq(e_, x);
  }
  void per_uav(const Key& k, const std::vector<Arr3>& x, size_t) {
    if (x.empty()) return;
    e_ << YAML::Key << k.name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& a : x) emit_seq(e_, a);
    e_ << YAML::EndSeq;
  }
  template <class T>
  void optional_section(const char* name, const char* doc, const bool& present, T& x) {
    if (present) section(name, doc, x);
  }
  // a list in flow style, so that an empty one reads []
  template <class T>
  void list(const char* name, const char*, std::vector<T>& x) {
    e_ << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (auto& item : x) write_section(e_, item);
    e_ << YAML::EndSeq;
  }
  template <class F>
  void custom(const Key& k, F field) {
    write_field(e_, k, field);
  }
  template <class E, size_t N>
  void choice(const Key& k, const E& x, const Names<E, N>& names) {
    e_ << YAML::Key << k.name << YAML::Value << names(x);
  }
  void bounds(const Key& k, const BoundPair& b, Applies a = {}) {
    if (!a.yes) return;
    e_ << YAML::Key << k.name << YAML::Value;
    if (!b.enabled) e_ << false;
    else e_ << YAML::Flow << YAML::BeginSeq << Num{b.min} << Num{b.max} << YAML::EndSeq;
  }
  void bound(const Key& k, const Bound& b, Applies a = {}) {
    if (!a.yes) return;
    e_ << YAML::Key << k.name << YAML::Value;
    if (b.enabled) e_ << Num{b.value};
    else e_ << false;
  }
  template <class T>
  void section(const char* name, const char*, T&& x) {
    e_ << YAML::Key << name << YAML::Value;
    write_section(e_, x, depth_ + 1);
  }
  template <class F>
  void compute(F&&) {}
  // a whole section: the top level and its sections as block maps, deeper
  // ones as flow maps
  template <class T>
  static void write_section(YAML::Emitter& e, T&& x, int depth = 2) {
    if (depth >= 2) e << YAML::Flow;
    e << YAML::BeginMap;
    Writer v(e, depth);
    describe(v, x);
    e << YAML::EndMap;
  }

 private:
  Writer(YAML::Emitter& e, int depth) : e_(e), depth_(depth) {}
  YAML::Emitter& e_;
  int depth_ = 0;
};

void write_field(YAML::Emitter& e, const Key& k, SeedField f) { e << YAML::Key << k.name << YAML::Value << f.seed; }

// the resolved UAVs as a list (the uav defaults are in every entry)
void write_field(YAML::Emitter& e, const Key& k, UavsField f) {
  e << YAML::Key << k.name << YAML::Value << YAML::BeginSeq;
  for (auto u : f.s.uavs) Writer::write_section(e, UavSection{u, true});
  e << YAML::EndSeq;
}

void write_field(YAML::Emitter& e, const Key& k, DirectionsField f) {
  e << YAML::Key << k.name << YAML::Value << YAML::BeginSeq;
  for (const auto& d : f.s.initial_cable_directions) emit_seq(e, d);
  e << YAML::EndSeq;
}

void write_shape(YAML::Emitter& e, const ShapeSpec& sh) {
  e << YAML::Key << kShapeKinds(sh.kind) << YAML::Value << YAML::Flow
    << YAML::BeginMap << YAML::Key << "center" << YAML::Value;
  emit_seq(e, sh.center);
  if (sh.kind == ShapeKind::circle) {
    e << YAML::Key << "radius" << YAML::Value << Num{sh.radius};
  } else {
    e << YAML::Key << "size" << YAML::Value;
    emit_seq(e, sh.size);
  }
  e << YAML::Key << "period" << YAML::Value << Num{sh.period} << YAML::Key << "start" << YAML::Value << Num{sh.start}
    << YAML::Key << "ramp" << YAML::Value << Num{sh.ramp} << YAML::Key << "attitude" << YAML::Value
    << (sh.tangent ? "tangent" : "fixed") << YAML::Key << "quaternion" << YAML::Value;
  emit_seq(e, sh.quaternion);
  e << YAML::EndMap;
}

void write_waypoints(YAML::Emitter& e, const ReferenceSpec& r) {
  e << YAML::Key << "waypoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : r.waypoints) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "t" << YAML::Value << Num{w.t} << YAML::Key << "position"
      << YAML::Value;
    emit_seq(e, w.position);
    e << YAML::Key << "quaternion" << YAML::Value;
    emit_seq(e, w.quaternion);
    if (w.velocity) {
      e << YAML::Key << "velocity" << YAML::Value;
      emit_seq(e, *w.velocity);
    }
    if (w.angular_velocity) {
      e << YAML::Key << "angular_velocity" << YAML::Value;
      emit_seq(e, *w.angular_velocity);
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
}

// a set point is the first waypoint, written as one; a file by its absolute
// path (read again on loading), a shape by its keys
void write_field(YAML::Emitter& e, const Key& k, ReferenceField f) {
  const ReferenceSpec& r = f.s.reference;
  e << YAML::Key << k.name << YAML::Value << YAML::BeginMap << YAML::Key << "tension" << YAML::Value << Num{r.tension};
  if (r.shape.kind != ShapeKind::none) {
    write_shape(e, r.shape);
  } else if (!r.file.empty()) {
    e << YAML::Key << "file" << YAML::Value << r.file;
  } else {
    write_waypoints(e, r);
  }
  if (r.shape.kind == ShapeKind::none && (!r.file.empty() || r.interpolation != Interpolation::min_jerk)) {
    e << YAML::Key << "interpolation" << YAML::Value << kInterpolations(r.interpolation);
  }
  e << YAML::EndMap;
}

// a controller's settings (GeometricSpec, PythonSpec) after its type
template <class Spec>
struct Typed {
  std::string type;
  Spec& spec;
};

template <class V, class Spec>
void describe(V& v, Typed<Spec> t) {
  v.word({"type", "", {}, ""}, t.type);
  describe(v, t.spec);
}

// a word, or the geometric or Python controller with its settings
void write_field(YAML::Emitter& e, const Key& k, ControllerField f) {
  e << YAML::Key << k.name << YAML::Value;
  if (f.s.controller == ControllerKind::geometric) {
    Writer::write_section(e, Typed<GeometricSpec>{kControllers(f.s.controller), f.s.geometric}, 1);
  } else if (f.s.controller == ControllerKind::python) {
    Writer::write_section(e, Typed<PythonSpec>{kControllers(f.s.controller), f.s.python}, 1);
  } else {
    e << kControllers(f.s.controller);
  }
}

}  // namespace

std::string to_yaml(const Scenario& scenario) {
  Scenario s = scenario;  // the writer visits the descriptions, which take mutable structs
  YAML::Emitter e;
  Writer::write_section(e, s, 0);
  return std::string(e.c_str()) + "\n";
}

}  // namespace cablesim::scenario
