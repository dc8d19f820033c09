// the key tables of docs/scenario.md, from the descriptions (describe.h).
#include "scenarios/docs.h"

#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "scenarios/describe.h"

namespace cablesim::scenario {

namespace {

// a number as the docs write it: 0.001, 40, 1e-9, 1e4 (no "e+04")
std::string num(double v) {
  std::ostringstream o;
  const double a = std::abs(v);
  if (a >= 1e4 || (a > 0 && a < 1e-4)) {
    o << std::scientific << std::setprecision(0) << v;
    // keep a mantissa with digits only where it has them (1.5e5)
    if (std::stod(o.str()) != v) {
      o.str("");
      o << std::scientific << std::setprecision(3) << v;
    }
  } else {
    o << v;
  }
  std::string t = o.str();
  const size_t e = t.find('e');
  if (e == std::string::npos) return t;
  std::string mant = t.substr(0, e), ex = t.substr(e + 1);
  if (mant.find('.') != std::string::npos) {
    while (mant.back() == '0') mant.pop_back();
    if (mant.back() == '.') mant.pop_back();
  }
  const bool neg = ex[0] == '-';
  ex = ex.substr(1);
  while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
  return mant + "e" + (neg ? "-" : "") + ex;
}

template <class A>
std::string listed(const A& a) {
  std::string s = "[";
  for (size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + num(a[i]);
  return s + "]";
}

std::string range(const Range& r) {
  return (r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) + (r.hi_open ? ")" : "]");
}

// a row per key: key | unit | default | range | meaning
class DocTable {
 public:
  // nested: the rows of subsections too (else only the section's own keys)
  explicit DocTable(std::string prefix = "", bool nested = true) : prefix_(std::move(prefix)), nested_(nested) {}
  void number(const Key& k, double x, Applies = {}) { row(k, num(x), range(k.range)); }
  void integer(const Key& k, int x, Applies = {}) { row(k, std::to_string(x), range(k.range)); }
  void flag(const Key& k, bool x) { row(k, x ? "true" : "false", "true, false"); }
  void word(const Key& k, const std::string& x) { row(k, "`" + x + "`", ""); }
  void vec3(const Key& k, const Arr3& x, Applies = {}) { row(k, listed(x), "each in " + range(k.range)); }
  void spread(const Key& k, const Arr3& x) { row(k, listed(x), "a number or 3, each in " + range(k.range)); }
  void quaternion(const Key& k, const Arr4& x) { row(k, listed(x), "unit norm"); }
  void optional(const Key& k, const std::optional<double>&) { row(k, "", range(k.range)); }
  void optional(const Key& k, const std::optional<Arr3>&) { row(k, "", "each in " + range(k.range)); }
  template <class T>
  void per_uav(const Key& k, const std::vector<T>&, size_t) { row(k, "", "one per UAV, each in " + range(k.range)); }
  template <class F>
  void custom(const Key& k, F) { row(k, "", k.range.lo < k.range.hi ? range(k.range) : ""); }
  template <class T>
  void optional_section(const char* name, const char* doc, bool, T& x) { section(name, doc, x); }
  // the keys of every entry, as name[].key
  template <class T>
  void list(const char* name, const char*, std::vector<T>&) {
    T entry;
    DocTable sub(prefix_ + name + "[].");
    describe(sub, entry);
    rows_ += sub.rows_;
  }
  template <class E, size_t N>
  void choice(const Key& k, E x, const Names<E, N>& names) {
    std::string all;
    for (size_t i = 0; i < N; ++i) all += std::string(i ? ", " : "") + "`" + names.words[i] + "`";
    row(k, std::string("`") + names(x) + "`", all);
  }
  void bounds(const Key& k, const BoundPair& b, Applies = {}) {
    row(k, b.enabled ? "[" + num(b.min) + ", " + num(b.max) + "]" : "false", "each in " + range(k.range) + ", or false");
  }
  void bound(const Key& k, const Bound& b, Applies = {}) {
    row(k, b.enabled ? num(b.value) : "false", range(k.range) + ", or false");
  }
  template <class T>
  void section(const char* name, const char*, T&& x) {
    if (!nested_) return;
    DocTable sub(prefix_ + name + ".");
    describe(sub, x);
    rows_ += sub.rows_;
  }
  template <class F>
  void compute(F&&) {}
  std::string table() const {
    return "| key | unit | default | range | meaning |\n|---|---|---|---|---|\n" + rows_;
  }

 private:
  void row(const Key& k, const std::string& def, const std::string& rng) {
    rows_ += "| `" + prefix_ + k.name + "` | " + k.unit + " | " + (k.default_text ? k.default_text : def) + " | " +
             rng + " | " + k.doc + " |\n";
  }
  std::string prefix_;
  bool nested_;
  std::string rows_;
};

template <class T>
std::string table_of(T&& x) {
  DocTable t;
  describe(t, x);
  return t.table();
}

}  // namespace

std::string key_table(const std::string& section) {
  Scenario s;  // the defaults
  if (section == "top level") {
    // the keys of the top level; its sections have their own tables
    DocTable t("", false);
    describe(t, s);
    return t.table();
  }
  if (section == "physics") return table_of(s.physics);
  if (section == "load") return table_of(s.load);
  if (section == "uav") {
    UavSpec u;
    return table_of(UavSection{u, true});
  }
  if (section == "uavs.ring") {
    RingSpec r;
    return table_of(r);
  }
  if (section == "cable") return table_of(s.cable);
  if (section == "log") return table_of(s.log);
  if (section == "nmpc.weights") return table_of(s.nmpc.weights);
  if (section == "nmpc.backoff") return table_of(s.nmpc.backoff);
  if (section == "nmpc.constraints") return table_of(ConstraintsSection{s.nmpc.constraints, true});
  if (section == "limits") return table_of(ConstraintsSection{s.limits, false});
  if (section == "nmpc.slack") return table_of(s.nmpc.slack);
  if (section == "nmpc.solver") return table_of(s.nmpc.solver);
  if (section == "nmpc.integral") return table_of(s.nmpc.integral);
  if (section == "inner_loop") return table_of(s.inner_loop);
  if (section == "timing") return table_of(s.timing);
  if (section == "video") return table_of(s.video);
  if (section == "controller.geometric") return table_of(s.geometric);
  if (section == "controller.python") return table_of(s.python);
  if (section == "nmpc") {
    // the keys of the section itself; its subsections have their own tables
    DocTable t("", false);
    describe(t, NmpcSection{s.nmpc, 0});
    return t.table();
  }
  if (section == "nmpc.model") return table_of(ModelSection{s.nmpc.model, 0});
  if (section == "disturbances.actuators") return table_of(s.disturbances.actuators);
  if (section == "disturbances.aerodynamics") return table_of(s.disturbances.aerodynamics);
  if (section == "disturbances.sensing") return table_of(s.disturbances.sensing);
  if (section == "disturbances.computation") return table_of(s.disturbances.computation);
  return "";
}

const std::vector<std::string>& described_sections() {
  static const std::vector<std::string> all = {
      "top level",      "physics",        "load",          "uav",         "uavs.ring",
      "cable",          "log",           "nmpc",        "nmpc.weights",
      "nmpc.backoff",   "nmpc.constraints", "nmpc.slack",  "nmpc.solver", "nmpc.integral",
      "nmpc.model",     "timing",        "limits",        "inner_loop",  "disturbances.actuators",
      "disturbances.aerodynamics", "disturbances.sensing", "disturbances.computation", "video",
      "controller.geometric", "controller.python"};
  return all;
}

std::string update_key_tables(const std::string& markdown, std::string* unknown) {
  static const std::string open = "<!-- keys ", close = "<!-- /keys -->";
  std::string out;
  size_t pos = 0;
  while (true) {
    const size_t a = markdown.find(open, pos);
    if (a == std::string::npos) break;
    const size_t name_end = markdown.find(" -->", a);
    const size_t b = markdown.find(close, name_end);
    if (name_end == std::string::npos || b == std::string::npos) break;
    const std::string name = markdown.substr(a + open.size(), name_end - a - open.size());
    const std::string table = key_table(name);
    if (table.empty() && unknown) *unknown = name;
    out += markdown.substr(pos, name_end + 4 - pos) + "\n" + table;
    pos = b;
  }
  return out + markdown.substr(pos);
}

}  // namespace cablesim::scenario
