// seeded fuzzing of the scenario loader and the libraries' checks: mutated
// shipped scenarios and random --set arguments either load or are refused
// with a located error (file, line, column, the user's key path), never with
// another exception, a crash or a hang.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sim/adapters.h"

using namespace cablesim;

namespace {

std::vector<std::string> shipped() {
  std::vector<std::string> texts;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(CABLESIM_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    std::stringstream b;
    b << in.rdbuf();
    texts.push_back(b.str());
  }
  return texts;
}

struct Outcome {
  int loaded = 0, refused = 0;
};

// loads (and checks) one input; a refusal must be located (and name the key
// when the file itself is well formed)
void try_one(const std::string& yaml, const std::vector<std::string>& sets, Outcome& o, const std::string& what,
             bool key_expected = false) {
  try {
    sim::check(scenario::load_string(yaml, "fuzz.yaml", sets));
    ++o.loaded;
  } catch (const scenario::ScenarioError& e) {
    ++o.refused;
    EXPECT_FALSE(e.file.empty()) << what << ": " << e.what();
    EXPECT_GE(e.line, 1) << what << ": " << e.what();
    EXPECT_GE(e.column, 1) << what << ": " << e.what();
    if (key_expected) {
      EXPECT_FALSE(e.key.empty()) << what << ": " << e.what();
    }
    const std::string head = e.file + ":" + std::to_string(e.line) + ":" + std::to_string(e.column) + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(head, 0), 0u) << what << ": " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": not a scenario error: " << e.what();
  }
}

// one mutation of a text: a character changed, a line dropped or doubled, a
// value replaced, a key renamed or indented deeper
std::string mutate(std::string t, std::mt19937_64& rng) {
  static const std::vector<std::string> values = {"~", "''", "'4'", "-1", "1e308", "nan", ".inf", "[1, 2]", "{a: 1}",
                                                  "true", "[]", "0", "-0.0", "1e-320", "x", "[[[[1]]]]", "---"};
  std::uniform_int_distribution<size_t> pos(0, t.empty() ? 0 : t.size() - 1);
  switch (rng() % 6) {
    case 0: {
      t[pos(rng)] = static_cast<char>(32 + rng() % 95);
      break;
    }
    case 1: {  // a line dropped
      const size_t a = t.rfind('\n', pos(rng));
      const size_t b = t.find('\n', a == std::string::npos ? 0 : a + 1);
      if (a != std::string::npos && b != std::string::npos) t.erase(a, b - a);
      break;
    }
    case 2: {  // a line doubled (a duplicated key)
      const size_t a = t.rfind('\n', pos(rng));
      const size_t b = t.find('\n', a == std::string::npos ? 0 : a + 1);
      if (a != std::string::npos && b != std::string::npos) t.insert(b, t.substr(a, b - a));
      break;
    }
    case 3: {  // the value after a ':' replaced
      const size_t c = t.find(": ", pos(rng));
      if (c != std::string::npos) {
        const size_t e = t.find('\n', c);
        t.replace(c + 2, (e == std::string::npos ? t.size() : e) - c - 2, values[rng() % values.size()]);
      }
      break;
    }
    case 4: {  // a key renamed
      const size_t c = t.find(':', pos(rng));
      if (c != std::string::npos && c > 0) t.insert(c, "_x");
      break;
    }
    default: {  // a line indented deeper
      const size_t a = t.find('\n', pos(rng));
      if (a != std::string::npos) t.insert(a + 1, "  ");
    }
  }
  return t;
}

// a --set argument: a path of the scenario's keys (or a broken one) and a value
std::string random_set(std::mt19937_64& rng) {
  static const std::vector<std::string> paths = {
      "duration",        "seed",           "load.mass",          "load.shape.type",     "uavs[0].mass",
      "uavs[9].mass",    "uavs[0x1].mass", "uavs.ring.count",    "cable.model",         "cable.stiffness",
      "nmpc.rate",       "nmpc.delay",     "nmpc.weights.q",     "nmpc.constraints.s_z_max",
      "limits.tension",  "nmpc.model.load_mass_scale",  "nmpc.solver.mode",  "inner_loop.gains.kR",
      "disturbances.aerodynamics.gusts",   "disturbances.sensing.noise.load_p.std",  "video.width",
      "load.",           ".load",          "load..mass",         "load[0]",             "name",
      "nonexistent.key", "uavs[-1].mass",  "reference.waypoints[0].t",  "initial_cable_directions"};
  static const std::vector<std::string> values = {"1",     "0",   "-1",    "1e9",     "abc",  "~",       "",
                                                  "[1, 2, 3]", "{x: 1}", "'2'",  "true",    "..",   "a b",     "rope",
                                                  "measured", "[]",  "1e-300", "[{t: 0}]", "50", "0.5"};
  return paths[rng() % paths.size()] + "=" + values[rng() % values.size()];
}

}  // namespace

TEST(FuzzInput, MutatedScenariosAndSetArgumentsAreLoadedOrRefusedWithALocation) {
  const std::vector<std::string> texts = shipped();
  ASSERT_GE(texts.size(), 27u);
  std::mt19937_64 rng(20261221);
  Outcome files, sets;
  for (int i = 0; i < 400; ++i) {
    const std::string& base = texts[rng() % texts.size()];
    std::string t = base;
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < n; ++k) t = mutate(t, rng);
    try_one(t, {}, files, "mutation " + std::to_string(i));
  }
  for (int i = 0; i < 300; ++i) {
    std::vector<std::string> s;
    const int n = 1 + static_cast<int>(rng() % 2);
    for (int k = 0; k < n; ++k) s.push_back(random_set(rng));
    try_one(texts[rng() % texts.size()], s, sets, "--set " + s[0], true);
  }
  // the mix exercises both outcomes
  EXPECT_GT(files.refused, 100);
  EXPECT_GT(files.loaded, 20);
  EXPECT_GT(sets.refused, 100);
  EXPECT_GT(sets.loaded, 10);
  std::printf("mutated files: %d loaded, %d refused; --set: %d loaded, %d refused\n", files.loaded, files.refused,
              sets.loaded, sets.refused);
}
