// the ranges the docs print are the ranges the loader and the libraries'
// checks apply: for every number key of the descriptions, a value at a
// closed end of its range is taken, a value at an open end or beyond is
// refused at that key (docs/scenario.md's tables come from the same ranges).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "scenarios/describe.h"
#include "sim/adapters.h"

using namespace cablesim;
using namespace cablesim::scenario;

namespace {

struct NumberKey {
  std::string path;
  Range range;
  bool integer = false;
};

// every number key of a description with its full path (keys that do not
// apply to the base scenario, lists, customs and vectors are left out)
class KeyCollector {
 public:
  explicit KeyCollector(std::vector<NumberKey>& out, std::string prefix = "") : out_(out), prefix_(std::move(prefix)) {}
  void number(const Key& k, double&, Applies a = {}) { add(k, a, false); }
  void integer(const Key& k, int&, Applies a = {}) { add(k, a, true); }
  void bound(const Key& k, Bound& b, Applies a = {}) {
    if (b.enabled) add(k, a, false);
  }
  void optional(const Key& k, std::optional<double>&) { add(k, {}, false); }
  void optional(const Key&, std::optional<Arr3>&) {}
  template <class... T>
  void flag(const Key&, T&&...) {}
  template <class... T>
  void word(const Key&, T&&...) {}
  template <class... T>
  void vec3(const Key&, T&&...) {}
  template <class... T>
  void spread(const Key&, T&&...) {}
  template <class... T>
  void quaternion(const Key&, T&&...) {}
  template <class... T>
  void choice(const Key&, T&&...) {}
  template <class... T>
  void bounds(const Key&, T&&...) {}
  template <class... T>
  void per_uav(const Key&, T&&...) {}
  template <class... T>
  void custom(const Key&, T&&...) {}
  template <class... T>
  void list(T&&...) {}
  template <class T>
  void optional_section(const char*, const char*, bool& present, T& x) {
    if (present) section(nullptr, nullptr, x);
  }
  template <class F>
  void compute(F&&) {}
  template <class T>
  void section(const char* name, const char*, T&& x) {
    KeyCollector sub(out_, name ? prefix_ + name + "." : prefix_);
    describe(sub, x);
  }

 private:
  void add(const Key& k, Applies a, bool integer) {
    if (a.yes) out_.push_back({prefix_ + k.name, k.range, integer});
  }
  std::vector<NumberKey>& out_;
  std::string prefix_;
};

const std::string kBase = std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml";

// the shortest text that reads back to v
std::string text(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// "" if the value loads and passes the libraries' checks, else the key the error names
std::string refused_at(const std::string& path, double v) {
  try {
    sim::check(load_file(kBase, {path + "=" + text(v)}));
  } catch (const ScenarioError& e) {
    return e.key.empty() ? "?" : e.key;
  }
  return "";
}

// a value beyond an end: a step of a hundredth of the end's size (1e-3 at 0), 1 for integers
double beyond(double end, double sign, bool integer) {
  if (integer) return end + sign;
  return end + sign * (end != 0 ? std::abs(end) * 0.01 : 1e-3);
}

std::vector<NumberKey> every_key() {
  Scenario s = load_file(kBase);
  std::vector<NumberKey> keys;
  KeyCollector c(keys);
  describe(c, s);
  // the uav defaults are read by the uavs key: their keys are those of every entry
  UavSpec u = s.uavs[0];
  KeyCollector uav(keys, "uavs[0].");
  describe(uav, UavSection{u, true});
  return keys;
}

}  // namespace

TEST(DocumentedRanges, EveryEndOfEveryRangeIsKeptByTheLoaderAndTheLibraries) {
  // closed ends refused for a reason of another key, each named: the check
  // that refuses them is not the range's own
  const std::map<std::string, std::string> other_reason = {
      {"physics.timestep=0.01", "the inner loop's 500 Hz are faster than the physics"},
      {"uavs[0].mass=100", "its 4 rotors of 12 N cannot carry it"},
      {"uavs[0].rotor_max_thrust=0.1", "4 rotors of 0.1 N cannot carry 1 kg"},
      {"uavs[0].arm_length=5", "the UAVs start closer than their arms"},
      {"inner_loop.rate=1e+05", "faster than the physics"},
      {"ground_height=10000", "the load starts below the floor"},
      {"nmpc.backoff.tension=1e+05", "it empties the planned tension range"},
      {"nmpc.backoff.thrust=1e+05", "it empties the planned thrust range"},
  };
  const std::vector<NumberKey> keys = every_key();
  ASSERT_GT(keys.size(), 60u);
  int ends = 0;
  for (const NumberKey& k : keys) {
    const Range& r = k.range;
    for (const auto& [end, open, sign] : {std::tuple{r.lo, r.lo_open, -1.0}, std::tuple{r.hi, r.hi_open, 1.0}}) {
      const std::string at = refused_at(k.path, end);
      const std::string name = k.path + "=" + text(end);
      if (open) {
        EXPECT_EQ(at, k.path) << name << " is outside the range but not refused there";
      } else if (!other_reason.count(name)) {
        EXPECT_EQ(at, "") << name << " is inside the documented range but refused at " << at;
      } else if (at == "") {
        ADD_FAILURE() << name << " is listed as refused for another reason but is taken: drop it from the list";
      }
      EXPECT_EQ(refused_at(k.path, beyond(end, sign, k.integer)), k.path) << k.path << " beyond " << end;
      ++ends;
    }
  }
  EXPECT_GT(ends, 120);
}
