// small helpers shared by the tests. a test calling summary_number links
// cablesim_campaign (its JSON reader).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <exception>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "campaign/json_value.h"
#include "scenarios/scenario.h"

namespace cablesim::testing {

// an empty folder of this name in the temporary directory, the process id
// appended (tests run in parallel); not created
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  return d;
}

// a whole file as a string (empty if it cannot be read)
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream b;
  b << f.rdbuf();
  return b.str();
}

// a CSV log as rows of numbers, and the index of a column
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

inline Csv read_csv(const std::filesystem::path& p) {
  Csv c;
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) c.header.push_back(cell);
  while (std::getline(f, line)) {
    std::stringstream r(line);
    std::vector<double> row;
    for (std::string cell; std::getline(r, cell, ',');) row.push_back(std::stod(cell));
    c.rows.push_back(row);
  }
  return c;
}

// the member at path ("tracking.position_error_m.t5": object keys separated by
// dots) of a parsed JSON value, or nullptr
inline const campaign::JsonValue* json_at(const campaign::JsonValue& root, const std::string& path) {
  const campaign::JsonValue* v = &root;
  size_t start = 0;
  while (v && start <= path.size()) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    v = v->find(key);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return v;
}

// a summary.json text parsed into root; fails the test when it is not JSON
inline bool parse_summary(const std::string& json, campaign::JsonValue& root) {
  try {
    root = campaign::parse_json(json, "summary.json");
  } catch (const std::exception& e) {
    ADD_FAILURE() << "summary.json does not parse: " << e.what();
    return false;
  }
  return true;
}

// the number at path in a summary.json text (see json_at; null is NaN, a boolean 1
// or 0). fails the test, naming the path, when the text is not JSON or the path is
// missing or not a number, and returns NaN then
inline double summary_number(const std::string& json, const std::string& path) {
  campaign::JsonValue root;
  if (!parse_summary(json, root)) return std::nan("");
  const campaign::JsonValue* v = json_at(root, path);
  if (!v) {
    ADD_FAILURE() << "summary.json has no key " << path;
    return std::nan("");
  }
  if (v->type == campaign::JsonValue::Type::null) return std::nan("");
  if (v->type == campaign::JsonValue::Type::boolean) return v->boolean ? 1.0 : 0.0;
  if (v->type != campaign::JsonValue::Type::number) {
    ADD_FAILURE() << "summary.json: " << path << " is not a number";
    return std::nan("");
  }
  return v->number;
}

// the path of the one object member named section anywhere in root ("" when none,
// "?" when several)
inline std::string json_section_path(const campaign::JsonValue& v, const std::string& section,
                                     const std::string& prefix = "") {
  std::string found;
  for (size_t i = 0; v.type == campaign::JsonValue::Type::object && i < v.keys.size(); ++i) {
    const std::string here = prefix.empty() ? v.keys[i] : prefix + "." + v.keys[i];
    std::string p = v.keys[i] == section && v.items[i].type == campaign::JsonValue::Type::object
                        ? here
                        : json_section_path(v.items[i], section, here);
    if (p.empty()) continue;
    if (!found.empty() || p == "?") return "?";
    found = p;
  }
  return found;
}

// the number "key" directly inside the one object named section (at any depth,
// e.g. section "position_error_m" is tracking.position_error_m) of a summary.json
// text; fails the test as summary_number(json, path) does, and also when no or
// several objects are named section
inline double summary_number(const std::string& json, const std::string& section, const std::string& key) {
  campaign::JsonValue root;
  if (!parse_summary(json, root)) return std::nan("");
  const std::string path = json_section_path(root, section);
  if (path.empty() || path == "?") {
    ADD_FAILURE() << "summary.json has " << (path.empty() ? "no" : "more than one") << " object " << section;
    return std::nan("");
  }
  return summary_number(json, path + "." + key);
}

// a minimal valid scenario: four UAVs on 4 m cables under a 4 kg box, the rest defaults
inline const char* kFourUavScenario = R"(name: t
duration: 1.0
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0], cable_length: 4.0}
)";

// the error of loading yaml (named s.yaml) with overrides; fails the test if it loads
inline scenario::ScenarioError error_of(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    scenario::load_string(yaml, "s.yaml", sets);
  } catch (const scenario::ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "scenario loaded but should not";
  return scenario::ScenarioError("", 0, 0, "", "");
}

}  // namespace cablesim::testing
