// small helpers shared by the tests.
#pragma once

#include <gtest/gtest.h>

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
