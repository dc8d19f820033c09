// strict reading of YAML maps: every key is typed, range-checked and consumed;
// unknown keys, wrong types, NaN or infinity are errors naming file, line,
// column and key path.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace cablesim::scenario {

// where errors point: the file, and the key paths set from the command line
struct Source {
  std::string file;
  std::map<std::string, std::string> overridden;  // key path -> "--set k=v"
  // the position of every section read (the readers record them)
  mutable std::map<std::string, Locations::Mark> sections = {};
};

[[noreturn]] void fail(const Source& src, const YAML::Node& node, const std::string& path,
                       const std::string& what);

class MapReader {
 public:
  // node must be a map (or null/undefined: treated as empty)
  MapReader(const Source& src, const YAML::Node& node, std::string path);

  bool has(const std::string& key) const;
  // the raw node of a key, marked as consumed
  YAML::Node take(const std::string& key);
  std::string path_of(const std::string& key) const;

  // within [lo, hi], or open at an end whose flag is set ((0, 1e6])
  double number(const std::string& key, double def, double lo, double hi, bool lo_open = false,
                bool hi_open = false);
  double required_number(const std::string& key, double lo, double hi);
  int integer(const std::string& key, int def, int lo, int hi);
  bool boolean(const std::string& key, bool def);
  std::string text(const std::string& key, const std::string& def);
  // one of the allowed words
  std::string choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& allowed);
  Arr3 vec3(const std::string& key, const Arr3& def, double lo, double hi);
  Arr4 vec4(const std::string& key, const Arr4& def, double lo, double hi);

  // error at a key of this map (or at the map itself when the key is absent)
  [[noreturn]] void fail_at(const std::string& key, const std::string& what) const;
  // throws for every key that was not consumed
  void finish() const;

  const Source& source() const { return src_; }
  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }

 private:
  const Source& src_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

// a scalar as a finite double within [lo, hi], or open at an end whose flag is set
double as_number(const Source& src, const YAML::Node& n, const std::string& path, double lo,
                 double hi, bool lo_open = false, bool hi_open = false);
// a sequence of exactly `size` finite numbers, each as as_number
std::vector<double> as_numbers(const Source& src, const YAML::Node& n, const std::string& path,
                               size_t size, double lo, double hi, bool lo_open = false, bool hi_open = false);

// apply "a.b[2].c=value" to a YAML tree (value parsed as YAML)
void apply_override(YAML::Node& root, const std::string& assignment, Source& src);

}  // namespace cablesim::scenario
