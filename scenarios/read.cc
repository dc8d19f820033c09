// the strict reader of a scenario: every section read by its description
// (describe.h) and checked (read_checks.h), with errors naming file, line,
// column and key path.
#include "scenarios/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "scenarios/describe.h"
#include "scenarios/geometry.h"
#include "scenarios/read_checks.h"
#include "scenarios/read_reference.h"
#include "scenarios/yaml_reader.h"

namespace cablesim::scenario {

namespace {

// a soft constraint given as a value, a [min, max] pair, or off (absent: as
// its default)
bool constraint_on(MapReader& r, const std::string& key, bool absent) {
  if (!r.has(key)) {
    r.take(key);
    return absent;
  }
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

void read_bounds(MapReader& r, const Key& k, double& lo, double& hi) {
  if (!r.has(k.name)) {
    r.take(k.name);
    return;
  }
  const Range& g = k.range;
  const auto v = as_numbers(r.source(), r.take(k.name), r.path_of(k.name), 2, g.lo, g.hi, g.lo_open, g.hi_open);
  if (v[0] >= v[1]) r.fail_at(k.name, "expected [min, max] with min < max");
  lo = v[0];
  hi = v[1];
}

// a number for every component, or a list of 3
Arr3 vec3_or_number(MapReader& r, const std::string& key, const Arr3& def, double lo, double hi) {
  if (r.has(key) && r.node()[key].IsScalar()) {
    const double v = r.number(key, 0, lo, hi);
    return {v, v, v};
  }
  return r.vec3(key, def, lo, hi);
}

// ---- the keys of irregular form (describe.h: custom)

void read_field(MapReader& r, const Key& k, DelayField f) {
  if (r.has(k.name) && r.node()[k.name].IsScalar() && r.node()[k.name].Scalar() == "measured") {
    r.take(k.name);
    f.n.delay_measured = true;
  } else {
    f.n.delay = r.number(k.name, f.n.delay, k.range.lo, k.range.hi);
  }
}

void read_field(MapReader& r, const Key& k, RotorsField f) {
  if (!r.has(k.name)) r.fail_at(k.name, "required key is missing (a list of rotor indices 0 to 3)");
  const YAML::Node rotors = r.take(k.name);
  if (!rotors.IsSequence() || rotors.size() == 0) r.fail_at(k.name, "expected a non-empty list of rotor indices 0 to 3");
  const auto v = as_numbers(r.source(), rotors, r.path_of(k.name), rotors.size(), -1e6, 1e6);
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string path = r.path_of(k.name) + "[" + std::to_string(i) + "]";
    if (v[i] != std::floor(v[i]) || v[i] < 0 || v[i] > 3) {
      fail(r.source(), rotors[i], path, "rotor " + rotors[i].Scalar() + " does not exist (0 to 3)");
    }
    const int rotor = static_cast<int>(v[i]);
    for (int q : f.rotors) {
      if (q == rotor) fail(r.source(), rotors[i], path, "rotor " + std::to_string(rotor) + " is listed twice");
    }
    f.rotors.push_back(rotor);
  }
}

void read_field(MapReader& r, const Key& k, NoiseField f) {
  MapReader nr(r.source(), r.take(k.name), r.path_of(k.name));
  if (nr.node().IsMap()) {
    std::string names;
    for (int i = 0; i < kMeasuredStates; ++i) names += std::string(i ? ", " : "") + measured_state_name(MeasuredState(i));
    for (const auto& kv : nr.node()) {
      bool known = false;
      for (int i = 0; i < kMeasuredStates; ++i) known |= kv.first.Scalar() == measured_state_name(MeasuredState(i));
      if (!known) fail(r.source(), kv.first, nr.path_of(kv.first.Scalar()), "no such measured state (" + names + ")");
    }
  }
  for (int i = 0; i < kMeasuredStates; ++i) {
    const MeasuredState m = MeasuredState(i);
    const char* key = measured_state_name(m);
    MapReader e(r.source(), nr.take(key), nr.path_of(key));
    // rotation vectors (rad) at most pi; the tilt of a cable direction at most
    // 0.5 (s + e stays far from zero); other states within 1e3 of their unit
    const bool rotation = m == MeasuredState::load_q || m == MeasuredState::uav_q;
    const double lim = rotation ? kPi : m == MeasuredState::cable_s ? 0.5 : 1e3;
    f.noise[i].bias = vec3_or_number(e, "bias", f.noise[i].bias, -lim, lim);
    f.noise[i].sigma = vec3_or_number(e, "std", f.noise[i].sigma, 0, lim);
    e.finish();
  }
  nr.finish();
}

void read_field(MapReader& r, const Key& k, SeedField f);
void read_field(MapReader& top, const Key& k, UavsField f);
void read_field(MapReader& top, const Key& k, DirectionsField f);
void read_field(MapReader& top, const Key& k, ReferenceField f);
void read_field(MapReader& top, const Key& k, ControllerField f);

// the reader of a section's description (describe.h): every key typed,
// range-checked and consumed, defaults from the struct
class Reader {
 public:
  explicit Reader(MapReader& r) : r_(r) {}
  void number(const Key& k, double& x, Applies a = {}) {
    if (applies(k, a)) x = number_in(k, x);
  }
  void integer(const Key& k, int& x, Applies a = {}) {
    if (applies(k, a)) x = r_.integer(k.name, x, static_cast<int>(k.range.lo), static_cast<int>(k.range.hi));
  }
  void flag(const Key& k, bool& x) { x = r_.boolean(k.name, x); }
  void word(const Key& k, std::string& x) {
    if (applies(k, {})) x = r_.text(k.name, x);
  }
  void vec3(const Key& k, Arr3& x, Applies a = {}) {
    if (applies(k, a)) x = r_.vec3(k.name, x, k.range.lo, k.range.hi);
  }
  void spread(const Key& k, Arr3& x) {
    if (applies(k, {})) x = vec3_or_number(r_, k.name, x, k.range.lo, k.range.hi);
  }
  void quaternion(const Key& k, Arr4& x) { x = unit_quaternion(r_, k.name, x); }
  template <class E, size_t N>
  void choice(const Key& k, E& x, const Names<E, N>& names) {
    const std::vector<std::string> allowed(names.words.begin(), names.words.end());
    names.parse(r_.choice(k.name, names(x), allowed), x);
  }
  // `false` switches a constraint off (its bounds keep their defaults)
  void bounds(const Key& k, BoundPair& b, Applies a = {}) {
    if (!applies(k, a)) return;
    b.enabled = constraint_on(r_, k.name, b.enabled);
    if (b.enabled) read_bounds(r_, k, b.min, b.max);
  }
  void bound(const Key& k, Bound& b, Applies a = {}) {
    if (!applies(k, a)) return;
    b.enabled = constraint_on(r_, k.name, b.enabled);
    if (b.enabled) b.value = number_in(k, b.value);
  }
  void optional(const Key& k, std::optional<double>& x) {
    if (!r_.has(k.name)) {
      r_.take(k.name);
      return;
    }
    x = number_in(k, 0);
  }
  void optional(const Key& k, std::optional<Arr3>& x) {
    if (r_.has(k.name)) x = r_.vec3(k.name, {}, k.range.lo, k.range.hi);
    else r_.take(k.name);
  }
  void per_uav(const Key& k, std::vector<double>& x, size_t n) {
    if (!r_.has(k.name)) {
      r_.take(k.name);
      return;
    }
    const auto v = as_numbers(r_.source(), r_.take(k.name), r_.path_of(k.name), n, k.range.lo, k.range.hi);
    x.assign(v.begin(), v.end());
  }
  void per_uav(const Key& k, std::vector<Arr3>& x, size_t n);
  template <class T>
  void section(const char* name, const char*, T&& x) {
    MapReader sub(r_.source(), r_.take(name), r_.path_of(name));
    read_section(sub, x);
  }
  template <class T>
  void optional_section(const char* name, const char* doc, bool& present, T& x) {
    present = r_.has(name);
    if (present) section(name, doc, x);
    else r_.take(name);
  }
  // a list of maps (absent or null: empty), each entry read by its description
  template <class T>
  void list(const char* name, const char*, std::vector<T>& x) {
    const YAML::Node list = r_.take(name);
    if (!list.IsDefined() || list.IsNull()) return;
    const std::string path = r_.path_of(name);
    if (!list.IsSequence()) fail(r_.source(), list, path, "expected a list");
    for (size_t i = 0; i < list.size(); ++i) {
      MapReader e(r_.source(), list[i], path + "[" + std::to_string(i) + "]");
      T item;
      read_section(e, item);
      x.push_back(item);
    }
  }
  template <class F>
  void custom(const Key& k, F field) {
    read_field(r_, k, field);
  }
  template <class F>
  void compute(F&& f) {
    f();
  }
  // reads a whole section from its map, then makes its checks
  template <class T>
  static void read_section(MapReader& r, T&& x) {
    Reader v(r);
    describe(v, x);
    check_read(r, x);
    r.finish();
  }

 private:
  // the key's number within its range, def when absent
  double number_in(const Key& k, double def) {
    return r_.number(k.name, def, k.range.lo, k.range.hi, k.range.lo_open, k.range.hi_open);
  }
  // a required key must be given; a key its section does not take here is
  // an error if given
  bool applies(const Key& k, Applies a) {
    if (k.default_text == kRequired && a.yes && !r_.has(k.name)) r_.fail_at(k.name, "required key is missing");
    if (a.yes) return true;
    if (r_.has(k.name)) r_.fail_at(k.name, a.why);
    return false;
  }
  MapReader& r_;
};

// one [x, y, z] per UAV
void Reader::per_uav(const Key& k, std::vector<Arr3>& x, size_t n) {
  if (!r_.has(k.name)) {
    r_.take(k.name);
    return;
  }
  const YAML::Node list = r_.take(k.name);
  const std::string path = r_.path_of(k.name);
  if (!list.IsSequence() || list.size() != n) {
    fail(r_.source(), list, path, "expected a list of one entry per UAV (" + std::to_string(n) + ")");
  }
  for (size_t i = 0; i < n; ++i) {
    const auto v = as_numbers(r_.source(), list[i], path + "[" + std::to_string(i) + "]", 3, k.range.lo, k.range.hi);
    x.push_back({v[0], v[1], v[2]});
  }
}

// uavs: a list of 2 to 10 entries, or the ring shorthand
void read_uavs(MapReader& top, Scenario& s) {
  // defaults shared by every UAV
  UavSpec defaults;
  {
    MapReader r(top.source(), top.take("uav"), "uav");
    Reader::read_section(r, UavSection{defaults, false});
  }
  if (!top.has("uavs")) top.fail_at("uavs", "required key is missing (a list of 2 to 10 UAVs, or {ring: ...})");
  const YAML::Node list = top.take("uavs");
  const Source& src = top.source();
  if (list.IsMap()) {
    MapReader outer(src, list, "uavs");
    if (!outer.has("ring")) outer.fail_at("ring", "expected a list of UAVs or {ring: {count, radius, cable_length}}");
    MapReader ring(src, outer.take("ring"), "uavs.ring");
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
    Reader::read_section(r, UavSection{u, true});
    s.uavs.push_back(u);
  }
}

// initial_cable_directions: 'vertical' (the default) or one unit vector per UAV
void read_initial_directions(MapReader& top, Scenario& s) {
  const Source& src = top.source();
  const size_t n = s.uavs.size();
  const YAML::Node d = top.take("initial_cable_directions");
  if (d.IsSequence()) {
    for (size_t i = 0; i < d.size(); ++i) {
      const std::string p = "initial_cable_directions[" + std::to_string(i) + "]";
      const auto v = as_numbers(src, d[i], p, 3, -1.5, 1.5);
      const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (std::abs(norm - 1) > 1e-3) fail(src, d[i], p, "must be a unit vector");
      // unit to rounding: kept as it is (see unit_quaternion)
      const double k = std::abs(norm - 1) > 4e-16 ? norm : 1.0;
      s.initial_cable_directions.push_back({v[0] / k, v[1] / k, v[2] / k});
    }
    if (s.initial_cable_directions.size() != n) {
      fail(src, d, "initial_cable_directions",
           "needs one direction per UAV (" + std::to_string(n) + "), got " + std::to_string(d.size()));
    }
    return;
  }
  if (d.IsDefined() && !d.IsNull() && !(d.IsScalar() && d.Scalar() == "vertical")) {
    fail(src, d, "initial_cable_directions", "expected 'vertical' or a list of unit vectors");
  }
  s.initial_cable_directions.assign(n, Arr3{0, 0, -1});
}

void read_field(MapReader& r, const Key& k, SeedField f) {
  f.seed = static_cast<unsigned>(r.integer(k.name, static_cast<int>(f.seed), static_cast<int>(k.range.lo),
                                           static_cast<int>(k.range.hi)));
}

void read_field(MapReader& top, const Key&, UavsField f) { read_uavs(top, f.s); }

void read_field(MapReader& top, const Key&, DirectionsField f) { read_initial_directions(top, f.s); }

void read_field(MapReader& top, const Key& k, ReferenceField f) {
  MapReader r(top.source(), top.take(k.name), top.path_of(k.name));
  read_reference(r, f.s);
}

// the Python controller's folder, absolute: relative to the scenario file's
void resolve_python_path(const MapReader& r, PythonSpec& p) {
  const std::filesystem::path file_dir = std::filesystem::path(r.source().file).parent_path();
  std::filesystem::path dir(p.path);
  if (dir.empty()) dir = file_dir.empty() ? std::filesystem::path(".") : file_dir;
  else if (dir.is_relative()) dir = file_dir / dir;
  p.path = std::filesystem::absolute(dir).lexically_normal().string();
}

// controller: a word, or {type: WORD, ...} with that controller's settings
// (the geometric and the Python controller have any; a Python controller
// needs its module and class)
void read_field(MapReader& top, const Key& k, ControllerField f) {
  const std::vector<std::string> allowed(kControllers.words.begin(), kControllers.words.end());
  if (!top.has(k.name) || top.node()[k.name].IsScalar()) {
    kControllers.parse(top.choice(k.name, kControllers(f.s.controller), allowed), f.s.controller);
    if (f.s.controller == ControllerKind::python)
      top.fail_at(k.name, "a Python controller needs {type: python, module: NAME, class: NAME}");
    return;
  }
  MapReader r(top.source(), top.take(k.name), top.path_of(k.name));
  if (!r.node().IsMap()) r.fail_at("type", "expected a controller's name or {type: NAME, ...}");
  if (!r.has("type")) r.fail_at("type", "required key is missing (the controller's name)");
  kControllers.parse(r.choice("type", "", allowed), f.s.controller);
  if (f.s.controller == ControllerKind::geometric) {
    Reader::read_section(r, f.s.geometric);
  } else if (f.s.controller == ControllerKind::python) {
    Reader::read_section(r, f.s.python);
    resolve_python_path(r, f.s.python);
  } else {
    r.finish();  // nmpc and hover take no settings here
  }
}

Scenario parse(const YAML::Node& root, Source& src) {
  Scenario s;
  s.source = src.file;
  MapReader top(src, root, "");
  Reader::read_section(top, s);
  s.locations.sections = src.sections;
  s.locations.overridden = src.overridden;
  return s;
}

// what the YAML parser takes without a clear word: a quote never closed (it
// would swallow the rest of the file) and flow collections nested so deeply
// that its recursion limit speaks of a "bad file"
void check_text(const std::string& text, const std::string& file) {
  constexpr int kMaxDepth = 64;
  int line = 1, column = 0, depth = 0, quote_line = 0, quote_column = 0;
  char quote = 0, prev = '\n';  // the last character outside a quote that is not a blank
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
    }
    if (quote) {
      if (quote == '"' && c == '\\') ++i;  // an escape: skip the escaped character
      else if (c == quote && quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') ++i;  // '' in '...'
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\n')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;  // a comment
      continue;
    }
    // a quote opens a quoted scalar where a scalar starts
    if ((c == '\'' || c == '"') && std::string_view(":-[{,\n").find(prev) != std::string_view::npos) {
      quote = c;
      quote_line = line;
      quote_column = column;
      continue;
    }
    if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) {
        throw ScenarioError(file, line, column, "", "lists and maps nested deeper than " + std::to_string(kMaxDepth));
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    if (c != ' ' && c != '\t') prev = c;
  }
  if (quote) throw ScenarioError(file, quote_line, quote_column, "", "a quote that is never closed");
}

// one YAML document (a second one, even after ---, is an error)
YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  check_text(text, file);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(file, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
  if (docs.size() > 1) {
    const YAML::Mark m = docs[1].Mark();
    throw ScenarioError(file, m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column + 1 : 1, "",
                        "a second YAML document: a scenario is one document");
  }
  return docs.empty() ? YAML::Node() : docs[0];
}

Scenario load_node(YAML::Node root, const std::string& file, const std::vector<std::string>& overrides) {
  Source src{file, {}};
  if (!root.IsMap()) throw ScenarioError(file, 1, 1, "", "a scenario must be a map of keys");
  for (const auto& o : overrides) apply_override(root, o, src);
  return parse(root, src);
}

}  // namespace

Scenario load_string(const std::string& yaml, const std::string& name_for_errors,
                     const std::vector<std::string>& overrides) {
  return load_node(parse_yaml(yaml, name_for_errors), name_for_errors, overrides);
}

std::string read_scenario_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw ScenarioError(path, 0, 0, "", "cannot open file: " + (ec ? ec.message() : std::strerror(ENOENT)));
  }
  if (!std::filesystem::is_regular_file(status)) throw ScenarioError(path, 0, 0, "", "not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) {
    throw ScenarioError(path, 0, 0, "",
                        "larger than the limit of " + std::to_string(kMaxFileBytes) + " bytes (" +
                            std::to_string(size) + " bytes)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, 0, "", std::string("cannot open file: ") + std::strerror(errno));
  // at most one byte more than the limit, should the file grow meanwhile
  std::string text(kMaxFileBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes) {
    throw ScenarioError(path, 0, 0, "", "larger than the limit of " + std::to_string(kMaxFileBytes) + " bytes");
  }
  return text;
}

Scenario load_file(const std::string& path, const std::vector<std::string>& overrides) {
  return load_node(parse_yaml(read_scenario_file(path), path), path, overrides);
}

}  // namespace cablesim::scenario
