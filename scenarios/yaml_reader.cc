#include "scenarios/yaml_reader.h"

#include <cmath>
#include <regex>
#include <sstream>
#include <variant>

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

// the first override below this path (it created the path's map), if any
const std::string* override_inside(const Source& src, const std::string& path) {
  for (const auto& [key, text] : src.overridden) {
    if (key.rfind(path + ".", 0) == 0 || key.rfind(path + "[", 0) == 0) return &text;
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
  Source src{s.source, loc.overridden, {}};
  if (const std::string* o = override_of(src, path)) return ScenarioError(s.source + " (" + *o + ")", 1, 1, path, what);
  // a check of a whole section also names a --set argument inside it
  const std::string* inside = override_inside(src, path);
  const std::string file = inside ? s.source + " (with " + *inside + ")" : s.source;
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
  const bool in_file = node.IsDefined() && node.Mark().line >= 0;
  if (in_file) {
    line = node.Mark().line + 1;
    column = node.Mark().column + 1;
  } else if (const std::string* o = override_inside(src, path)) {
    // a key no file holds: made by the --set that wrote below it
    throw ScenarioError(src.file + " (" + *o + ")", 1, 1, path, what);
  }
  throw ScenarioError(src.file, line, column, path, what);
}

double as_number(const Source& src, const YAML::Node& n, const std::string& path, double lo,
                 double hi, bool lo_open, bool hi_open) {
  if (n.IsNull()) fail(src, n, path, "expected a number, got null");
  if (!n.IsScalar()) fail(src, n, path, "expected a number");
  // a quoted scalar is a string, whatever it spells
  if (n.Tag() == "!") fail(src, n, path, "expected a number, got the string '" + n.Scalar() + "'");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(src, n, path, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(src, n, path, "must be finite, got '" + n.Scalar() + "'");
  if (v < lo || v > hi || (lo_open && v == lo) || (hi_open && v == hi)) {
    fail(src, n, path, "value " + fmt(v) + " out of range " + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
                           (hi_open ? ")" : "]"));
  }
  return v;
}

std::vector<double> as_numbers(const Source& src, const YAML::Node& n, const std::string& path,
                               size_t size, double lo, double hi, bool lo_open, bool hi_open) {
  if (!n.IsSequence() || n.size() != size) {
    fail(src, n, path, "expected a list of " + std::to_string(size) + " numbers" + (n.IsNull() ? ", got null" : ""));
  }
  std::vector<double> out;
  for (size_t i = 0; i < size; ++i) {
    out.push_back(as_number(src, n[i], path + "[" + std::to_string(i) + "]", lo, hi, lo_open, hi_open));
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

// a key given with any value, null included (a null is refused where a
// value is required: the readers of numbers, words and lists say so)
bool MapReader::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

YAML::Node MapReader::take(const std::string& key) {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return node_[key];
}

void MapReader::fail_at(const std::string& key, const std::string& what) const {
  if (node_.IsMap() && node_[key].IsDefined()) fail(src_, node_[key], path_of(key), what);
  fail(src_, node_, path_of(key), what);
}

double MapReader::number(const std::string& key, double def, double lo, double hi, bool lo_open, bool hi_open) {
  if (!has(key)) {
    take(key);
    return def;
  }
  return as_number(src_, take(key), path_of(key), lo, hi, lo_open, hi_open);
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
    if (n.IsScalar() && n.Tag() != "!") return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(src_, n, path_of(key), n.IsNull() ? "expected true or false, got null" : "expected true or false");
}

std::string MapReader::text(const std::string& key, const std::string& def) {
  if (!has(key)) {
    take(key);
    return def;
  }
  const YAML::Node n = take(key);
  if (n.IsNull()) fail(src_, n, path_of(key), "expected a word, got null");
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

namespace {

// the part of a --set argument at column (1-based) of the argument
[[noreturn]] void bad_override(const std::string& assignment, size_t column, const std::string& path,
                               const std::string& what) {
  throw ScenarioError("--set " + assignment, 1, static_cast<int>(column), path, what);
}

// a key path: key(.key|[index])*, keys words of letters, digits and _, indices decimal
std::vector<std::variant<std::string, size_t>> parse_key_path(const std::string& assignment, const std::string& path) {
  static const std::regex key_re("[A-Za-z_][A-Za-z0-9_]*");
  std::vector<std::variant<std::string, size_t>> parts;
  size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      const std::string digits = path.substr(i + 1, close == std::string::npos ? std::string::npos : close - i - 1);
      if (close == std::string::npos || digits.empty() || digits.size() > 6 ||
          digits.find_first_not_of("0123456789") != std::string::npos) {
        bad_override(assignment, i + 1, path, "a list index is a decimal number in [ ]");
      }
      parts.emplace_back(static_cast<size_t>(std::stoul(digits)));
      i = close + 1;
    } else {
      if (i > 0) {
        if (path[i] != '.') bad_override(assignment, i + 1, path, "expected . or [ after a key");
        ++i;
      }
      const size_t stop = path.find_first_of(".[", i);
      const std::string key = path.substr(i, stop == std::string::npos ? std::string::npos : stop - i);
      if (!std::regex_match(key, key_re)) {
        bad_override(assignment, i + 1, path, "expected a key (letters, digits, _) at '" + path.substr(i) + "'");
      }
      parts.emplace_back(key);
      i = stop == std::string::npos ? path.size() : stop;
    }
  }
  return parts;
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& assignment, Source& src) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) bad_override(assignment, 1, assignment, "expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  const auto parts = parse_key_path(assignment, path);
  if (!std::holds_alternative<std::string>(parts.front())) bad_override(assignment, 1, path, "expected a key first");
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    bad_override(assignment, eq + 2, path, "bad value: " + e.msg);
  }
  if (value.IsNull()) bad_override(assignment, eq + 2, path, "needs a value (null and empty are not one)");
  // walk the tree: map keys are created, list elements must exist
  YAML::Node cur = root;
  std::string walked;
  for (size_t k = 0; k < parts.size(); ++k) {
    const bool last = k + 1 == parts.size();
    if (const auto* key = std::get_if<std::string>(&parts[k])) {
      walked += (walked.empty() ? "" : ".") + *key;
      if (!cur.IsMap() && cur.IsDefined() && !cur.IsNull()) bad_override(assignment, 1, walked, "is not inside a map");
      if (last) {
        cur[*key] = value;
        break;
      }
      YAML::Node next = cur[*key];
      cur.reset(next);
    } else {
      const size_t index = std::get<size_t>(parts[k]);
      walked += "[" + std::to_string(index) + "]";
      if (!cur.IsSequence() || index >= cur.size()) bad_override(assignment, 1, walked, "no such list element");
      if (last) {
        cur[index] = value;
        break;
      }
      YAML::Node next = cur[index];
      cur.reset(next);
    }
  }
  src.overridden[path] = "--set " + assignment;
}

}  // namespace cablesim::scenario
