// small helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace cablesim::testing {

// a whole file as a string (empty if it cannot be read)
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream b;
  b << f.rdbuf();
  return b.str();
}

// the number of "key": inside the object "section": of a summary.json text (the
// first occurrence after the section's key); NaN when absent or null
inline double summary_number(const std::string& json, const std::string& section, const std::string& key) {
  const size_t sec = json.find("\"" + section + "\":");
  if (sec == std::string::npos) return std::nan("");
  const size_t k = json.find("\"" + key + "\":", sec);
  if (k == std::string::npos) return std::nan("");
  const char* start = json.c_str() + k + key.size() + 3;
  char* end = nullptr;
  const double v = std::strtod(start, &end);
  return end == start ? std::nan("") : v;
}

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
