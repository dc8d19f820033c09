#include "scenarios/yaml_reader.h"

#include <cmath>
#include <sstream>

namespace cablesim::scenario {

namespace {

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// the override that set this path or one of its parents, if any
const std::string* override_of(const Source& src, const std::string& path) {
  for (const auto& [key, text] : src.overridden) {
    if (path == key || path.rfind(key + ".", 0) == 0 || path.rfind(key + "[", 0) == 0) return &text;
  }
  return nullptr;
}

}  // namespace

ScenarioError::ScenarioError(const std::string& file_, int line_, int column_,
                             const std::string& key_, const std::string& what)
    : std::runtime_error(file_ + ":" + std::to_string(line_) + ":" + std::to_string(column_) +
                         ": " + (key_.empty() ? std::string() : key_ + ": ") + what),
      file(file_),
      key(key_),
      line(line_),
      column(column_) {}

ScenarioError error_at(const Scenario& s, const std::string& path, const std::string& what) {
  const Locations& loc = s.locations;
  Source src{loc.file, loc.overridden, {}};
  if (const std::string* o = override_of(src, path)) return ScenarioError(loc.file + " (" + *o + ")", 1, 1, path, what);
  // a check of a whole section also names the --set arguments inside it
  std::string inside;
  for (const auto& [key, text] : loc.overridden) {
    if (key.rfind(path + ".", 0) == 0 || key.rfind(path + "[", 0) == 0) inside += (inside.empty() ? "" : ", ") + text;
  }
  const std::string file = inside.empty() ? loc.file : loc.file + " (with " + inside + ")";
  // the section itself, or the nearest enclosing one that was read from the file
  for (std::string p = path;; p = p.substr(0, p.find_last_of(".["))) {
    const auto it = loc.sections.find(p);
    if (it != loc.sections.end()) return ScenarioError(file, it->second.line, it->second.column, path, what);
    if (p.find_first_of(".[") == std::string::npos) break;
  }
  return ScenarioError(file, 1, 1, path, what);
}

void fail(const Source& src, const YAML::Node& node, const std::string& path,
          const std::string& what) {
  if (const std::string* o = override_of(src, path)) {
    throw ScenarioError(src.file + " (" + *o + ")", 1, 1, path, what);
  }
  int line = 1, column = 1;
  if (node.IsDefined()) {
    const YAML::Mark m = node.Mark();
    if (m.line >= 0) {
      line = m.line + 1;
      column = m.column + 1;
    }
  }
  throw ScenarioError(src.file, line, column, path, what);
}

double as_number(const Source& src, const YAML::Node& n, const std::string& path, double lo,
                 double hi) {
  if (!n.IsScalar()) fail(src, n, path, "expected a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(src, n, path, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(src, n, path, "must be finite, got '" + n.Scalar() + "'");
  if (v < lo || v > hi) {
    fail(src, n, path, "value " + fmt(v) + " out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
  }
  return v;
}

std::vector<double> as_numbers(const Source& src, const YAML::Node& n, const std::string& path,
                               size_t size, double lo, double hi) {
  if (!n.IsSequence() || n.size() != size) {
    fail(src, n, path, "expected a list of " + std::to_string(size) + " numbers");
  }
  std::vector<double> out;
  for (size_t i = 0; i < size; ++i) {
    out.push_back(as_number(src, n[i], path + "[" + std::to_string(i) + "]", lo, hi));
  }
  return out;
}

MapReader::MapReader(const Source& src, const YAML::Node& node, std::string path)
    : src_(src), node_(node), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    fail(src_, node_, path_.empty() ? "(top level)" : path_, "expected a map of keys");
  }
  // yaml-cpp keeps one of two equal keys silently: refuse them
  if (node_.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      if (!seen.insert(kv.first.Scalar()).second) fail(src_, kv.first, path_of(kv.first.Scalar()), "duplicate key");
    }
  }
  // where the section is, for checks made after loading (error_at)
  if (node_.IsDefined() && node_.Mark().line >= 0) {
    src_.sections[path_] = {node_.Mark().line + 1, node_.Mark().column + 1};
  }
}

std::string MapReader::path_of(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool MapReader::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node MapReader::take(const std::string& key) {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

void MapReader::fail_at(const std::string& key, const std::string& what) const {
  if (node_.IsMap() && node_[key].IsDefined()) fail(src_, node_[key], path_of(key), what);
  fail(src_, node_, path_of(key), what);
}

double MapReader::number(const std::string& key, double def, double lo, double hi) {
  if (!has(key)) {
    take(key);
    return def;
  }
  return as_number(src_, take(key), path_of(key), lo, hi);
}

double MapReader::required_number(const std::string& key, double lo, double hi) {
  if (!has(key)) fail_at(key, "required key is missing");
  return number(key, 0, lo, hi);
}

int MapReader::integer(const std::string& key, int def, int lo, int hi) {
  if (!has(key)) {
    take(key);
    return def;
  }
  const YAML::Node n = take(key);
  const double v = as_number(src_, n, path_of(key), lo, hi);
  if (v != std::floor(v)) fail(src_, n, path_of(key), "expected an integer");
  return static_cast<int>(v);
}

bool MapReader::boolean(const std::string& key, bool def) {
  if (!has(key)) {
    take(key);
    return def;
  }
  const YAML::Node n = take(key);
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(src_, n, path_of(key), "expected true or false");
}

std::string MapReader::text(const std::string& key, const std::string& def) {
  if (!has(key)) {
    take(key);
    return def;
  }
  const YAML::Node n = take(key);
  if (!n.IsScalar()) fail(src_, n, path_of(key), "expected a string");
  return n.Scalar();
}

std::string MapReader::choice(const std::string& key, const std::string& def,
                              const std::vector<std::string>& allowed) {
  const std::string v = text(key, def);
  for (const auto& a : allowed) {
    if (v == a) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
  fail_at(key, "'" + v + "' is not one of " + list);
}

Arr3 MapReader::vec3(const std::string& key, const Arr3& def, double lo, double hi) {
  if (!has(key)) {
    take(key);
    return def;
  }
  const auto v = as_numbers(src_, take(key), path_of(key), 3, lo, hi);
  return {v[0], v[1], v[2]};
}

Arr4 MapReader::vec4(const std::string& key, const Arr4& def, double lo, double hi) {
  if (!has(key)) {
    take(key);
    return def;
  }
  const auto v = as_numbers(src_, take(key), path_of(key), 4, lo, hi);
  return {v[0], v[1], v[2], v[3]};
}

void MapReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_.count(key)) fail(src_, kv.first, path_of(key), "unknown key");
  }
}

void apply_override(YAML::Node& root, const std::string& assignment, Source& src) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set", 1, 1, assignment, "expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set", 1, static_cast<int>(eq) + 2, path, "bad value: " + e.msg);
  }
  // split "a.b[2].c" into map keys and sequence indices
  YAML::Node cur = root;
  size_t i = 0;
  std::string walked;
  while (i < path.size()) {
    const size_t stop = path.find_first_of(".[", i);
    std::string key = path.substr(i, stop == std::string::npos ? std::string::npos : stop - i);
    const bool last_key = stop == std::string::npos;
    if (!key.empty()) {
      walked += (walked.empty() ? "" : ".") + key;
      if (!cur.IsMap() && cur.IsDefined() && !cur.IsNull()) {
        throw ScenarioError("--set", 1, 1, walked, "is not inside a map");
      }
      if (last_key) {
        cur[key] = value;
        break;
      }
      YAML::Node next = cur[key];
      cur.reset(next);
    }
    i = stop;
    if (path[i] == '.') {
      ++i;
      continue;
    }
    // an index [k]
    const size_t close = path.find(']', i);
    if (close == std::string::npos) throw ScenarioError("--set", 1, 1, path, "missing ]");
    int index = -1;
    try {
      index = std::stoi(path.substr(i + 1, close - i - 1));
    } catch (const std::exception&) {
    }
    walked += path.substr(i, close - i + 1);
    if (!cur.IsSequence() || index < 0 || index >= static_cast<int>(cur.size())) {
      throw ScenarioError("--set", 1, 1, walked, "no such list element");
    }
    i = close + 1;
    if (i >= path.size()) {
      cur[index] = value;
      break;
    }
    YAML::Node next = cur[index];
    cur.reset(next);
    if (path[i] == '.') ++i;
  }
  src.overridden[path] = "--set " + assignment;
}

}  // namespace cablesim::scenario
