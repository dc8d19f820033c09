#include "scenarios/read_reference.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "scenarios/geometry.h"
#include "scenarios/keys.h"

namespace cablesim::scenario {

Arr4 unit_quaternion(MapReader& r, const std::string& key, const Arr4& def) {
  Arr4 q = r.vec4(key, def, -1.5, 1.5);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(n - 1.0) > 1e-3) {
    std::ostringstream o;
    o << "quaternion must have unit norm (w x y z), its norm is " << n;
    r.fail_at(key, o.str());
  }
  // a quaternion already unit to rounding (as a run's scenario.yaml writes
  // it) is kept as it is, so that it reads back to the same numbers
  if (std::abs(n - 1.0) > 4e-16) {
    for (double& c : q) c /= n;
  }
  return q;
}

namespace {

constexpr double kMaxSpeed = 1e3;  // m/s and rad/s: the bound of a given velocity

Arr3 initial_com(const Scenario& s) {
  const Arr3 c = rotate(s.load.quaternion, s.load.com_offset);
  return {s.load.position[0] + c[0], s.load.position[1] + c[1], s.load.position[2] + c[2]};
}

std::optional<Arr3> optional_vec3(MapReader& r, const std::string& key) {
  if (!r.has(key)) {
    r.take(key);
    return std::nullopt;
  }
  return r.vec3(key, {0, 0, 0}, -kMaxSpeed, kMaxSpeed);
}

Interpolation read_interpolation(MapReader& r, Interpolation def) {
  const std::vector<std::string> allowed(kInterpolations.words.begin(), kInterpolations.words.end());
  Interpolation out = def;
  kInterpolations.parse(r.choice("interpolation", kInterpolations(def), allowed), out);
  return out;
}

// the spline makes its own velocities; min_snap rests at every waypoint
bool refuses_velocities(Interpolation how) { return how == Interpolation::spline || how == Interpolation::min_snap; }
std::string velocities_refused(Interpolation how) {
  if (how == Interpolation::min_snap) return "interpolation min_snap rests at every waypoint: give velocities with min_jerk or hermite";
  return "interpolation spline makes its own velocities: give velocities with min_jerk or hermite";
}
void check_spline(const MapReader& r, const std::string& where, const ReferenceSpec& ref) {
  if (!refuses_velocities(ref.interpolation)) return;
  for (const auto& w : ref.waypoints) {
    if (w.velocity || w.angular_velocity) r.fail_at(where, velocities_refused(ref.interpolation));
  }
}

void read_waypoint_list(MapReader& r, Scenario& s) {
  ReferenceSpec& ref = s.reference;
  const YAML::Node list = r.take("waypoints");
  const std::string path = r.path_of("waypoints");
  if (!list.IsSequence() || list.size() == 0) fail(r.source(), list, path, "expected a non-empty list");
  const Arr3 com = initial_com(s);
  for (size_t i = 0; i < list.size(); ++i) {
    MapReader w(r.source(), list[i], path + "[" + std::to_string(i) + "]");
    Waypoint p;
    p.t = w.required_number("t", 0, 3600);
    if (!ref.waypoints.empty() && p.t <= ref.waypoints.back().t) w.fail_at("t", "waypoint times must increase");
    if (!w.has("position")) w.fail_at("position", "required key is missing");
    p.position = w.vec3("position", com, -1e4, 1e4);
    p.quaternion = unit_quaternion(w, "quaternion", ref.waypoints.empty() ? s.load.quaternion : ref.waypoints.back().quaternion);
    p.velocity = optional_vec3(w, "velocity");
    p.angular_velocity = optional_vec3(w, "angular_velocity");
    if (refuses_velocities(ref.interpolation) && (p.velocity || p.angular_velocity)) {
      w.fail_at(p.velocity ? "velocity" : "angular_velocity", velocities_refused(ref.interpolation));
    }
    w.finish();
    ref.waypoints.push_back(p);
  }
}

// ---- the CSV file: a header naming the columns, then one row per sample

struct Csv {
  std::string file;
  std::vector<std::string> names;
};

[[noreturn]] void csv_fail(const Csv& c, int line, int column, const std::string& what) {
  throw ScenarioError(c.file, line, column, "reference.file", what);
}

// the cells of one line with their 1-based columns
std::vector<std::pair<std::string, int>> split_cells(const std::string& line) {
  std::vector<std::pair<std::string, int>> out;
  size_t start = 0;
  while (true) {
    const size_t end = line.find(',', start);
    std::string cell = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const size_t a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    out.push_back({a == std::string::npos ? "" : cell.substr(a, b - a + 1),
                   static_cast<int>(start + (a == std::string::npos ? 0 : a)) + 1});
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

// the column of every known name (-1: absent); the first eight are required
std::array<int, 14> csv_columns(const Csv& c, const std::string& header) {
  static const char* known[14] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"};
  std::array<int, 14> col;
  col.fill(-1);
  const auto cells = split_cells(header);
  for (size_t j = 0; j < cells.size(); ++j) {
    int k = 0;
    while (k < 14 && cells[j].first != known[k]) ++k;
    if (k == 14) csv_fail(c, 1, cells[j].second, "unknown column '" + cells[j].first + "' (t x y z qw qx qy qz, optional vx vy vz wx wy wz)");
    if (col[k] >= 0) csv_fail(c, 1, cells[j].second, "column '" + cells[j].first + "' is given twice");
    col[k] = static_cast<int>(j);
  }
  for (int k = 0; k < 8; ++k) {
    if (col[k] < 0) csv_fail(c, 1, 1, std::string("required column '") + known[k] + "' is missing");
  }
  for (int g = 8; g < 14; g += 3) {
    if ((col[g] >= 0) != (col[g + 1] >= 0) || (col[g] >= 0) != (col[g + 2] >= 0)) {
      csv_fail(c, 1, 1, std::string("give all three of ") + known[g] + " " + known[g + 1] + " " + known[g + 2] + " or none");
    }
  }
  return col;
}

double csv_number(const Csv& c, const std::pair<std::string, int>& cell, int line, double lo, double hi) {
  double v = 0;
  const char* b = cell.first.data();
  const auto r = std::from_chars(b, b + cell.first.size(), v);
  if (cell.first.empty() || r.ec != std::errc() || r.ptr != b + cell.first.size()) {
    csv_fail(c, line, cell.second, "expected a number, got '" + cell.first + "'");
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream o;
    o << "value " << cell.first << " out of range [" << lo << ", " << hi << "]";
    csv_fail(c, line, cell.second, o.str());
  }
  return v;
}

Waypoint csv_row(const Csv& c, const std::array<int, 14>& col, const std::string& text, int line) {
  const auto cells = split_cells(text);
  const size_t want = static_cast<size_t>(*std::max_element(col.begin(), col.end())) + 1;
  if (cells.size() < want) csv_fail(c, line, static_cast<int>(text.size()) + 1, "expected " + std::to_string(want) + " columns");
  auto num = [&](int k, double lo, double hi) { return csv_number(c, cells[col[k]], line, lo, hi); };
  Waypoint w;
  w.t = num(0, 0, 3600);
  for (int j = 0; j < 3; ++j) w.position[j] = num(1 + j, -1e4, 1e4);
  for (int j = 0; j < 4; ++j) w.quaternion[j] = num(4 + j, -1.5, 1.5);
  const double n = std::sqrt(w.quaternion[0] * w.quaternion[0] + w.quaternion[1] * w.quaternion[1] +
                             w.quaternion[2] * w.quaternion[2] + w.quaternion[3] * w.quaternion[3]);
  if (std::abs(n - 1.0) > 1e-3) csv_fail(c, line, cells[col[4]].second, "quaternion qw qx qy qz must have unit norm");
  if (std::abs(n - 1.0) > 4e-16) {
    for (double& x : w.quaternion) x /= n;
  }
  if (col[8] >= 0) w.velocity = Arr3{num(8, -kMaxSpeed, kMaxSpeed), num(9, -kMaxSpeed, kMaxSpeed), num(10, -kMaxSpeed, kMaxSpeed)};
  if (col[11] >= 0) {
    w.angular_velocity = Arr3{num(11, -kMaxSpeed, kMaxSpeed), num(12, -kMaxSpeed, kMaxSpeed), num(13, -kMaxSpeed, kMaxSpeed)};
  }
  return w;
}

void read_csv_file(MapReader& r, ReferenceSpec& ref) {
  std::filesystem::path p(r.text("file", ""));
  if (p.empty()) r.fail_at("file", "expected the path of a CSV file");
  if (p.is_relative()) p = std::filesystem::path(r.source().file).parent_path() / p;
  Csv c{std::filesystem::absolute(p).lexically_normal().string(), {}};
  std::string text;
  try {
    text = read_scenario_file(c.file);
  } catch (const ScenarioError& e) {
    r.fail_at("file", e.what());
  }
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) csv_fail(c, 1, 1, "empty file: expected a header t,x,y,z,qw,qx,qy,qz");
  const auto col = csv_columns(c, line);
  for (int k = 2; std::getline(in, line); ++k) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const Waypoint w = csv_row(c, col, line, k);
    if (!ref.waypoints.empty() && w.t <= ref.waypoints.back().t) csv_fail(c, k, 1, "times must increase");
    ref.waypoints.push_back(w);
  }
  if (ref.waypoints.empty()) csv_fail(c, 2, 1, "no samples after the header");
  ref.file = c.file;
}

ShapeSpec read_shape(MapReader& top, const std::string& key, ShapeKind kind, const Scenario& s) {
  MapReader r(top.source(), top.take(key), top.path_of(key));
  ShapeSpec sh;
  sh.kind = kind;
  sh.center = r.vec3("center", initial_com(s), -1e4, 1e4);
  if (kind == ShapeKind::circle) {
    sh.radius = r.number("radius", sh.radius, 1e-3, 1e4);
  } else {
    const auto v = r.has("size") ? as_numbers(r.source(), r.take("size"), r.path_of("size"), 2, 1e-3, 1e4)
                                 : (r.take("size"), std::vector<double>{sh.size[0], sh.size[1]});
    sh.size = {v[0], v[1]};
  }
  sh.period = r.number("period", sh.period, 0.1, 3600);
  sh.start = r.number("start", 0, 0, 3600);
  sh.ramp = r.number("ramp", sh.period, 0, 3600);
  sh.tangent = r.choice("attitude", "fixed", {"fixed", "tangent"}) == "tangent";
  sh.quaternion = unit_quaternion(r, "quaternion", s.load.quaternion);
  r.finish();
  return sh;
}

}  // namespace

void read_reference(MapReader& r, Scenario& s) {
  ReferenceSpec& ref = s.reference;
  // defaults: hold the initial pose with every cable carrying an equal share
  ref.tension = r.number("tension", s.load.mass * kGravity / s.uavs.size(), 0, 1e4);
  const char* sources[] = {"waypoints", "file", "circle", "figure_eight"};
  std::string given = r.has("position") || r.has("quaternion") ? (r.has("position") ? "position" : "quaternion") : "";
  for (const char* k : sources) {
    if (!r.has(k)) continue;
    if (!given.empty()) r.fail_at(k, "give one of position/quaternion, waypoints, file, circle or figure_eight, not " + given + " and " + k);
    given = k;
  }
  const bool interpolated = given == "waypoints" || given == "file";
  if (r.has("interpolation") && !interpolated) r.fail_at("interpolation", "only with waypoints or file");
  if (given == "circle" || given == "figure_eight") {
    ref.shape = read_shape(r, given, given == "circle" ? ShapeKind::circle : ShapeKind::figure_eight, s);
    // the start of the path, for the readers of the first waypoint
    Waypoint w;
    w.position = ref.shape.center;
    if (ref.shape.kind == ShapeKind::circle) w.position[0] += ref.shape.radius;
    w.quaternion = ref.shape.quaternion;
    ref.waypoints.push_back(w);
  } else if (given == "file") {
    read_csv_file(r, ref);
    const bool v = ref.waypoints.front().velocity || ref.waypoints.front().angular_velocity;
    ref.interpolation = read_interpolation(r, v ? Interpolation::hermite : Interpolation::spline);
    check_spline(r, "interpolation", ref);
  } else if (given == "waypoints") {
    ref.interpolation = read_interpolation(r, Interpolation::min_jerk);
    read_waypoint_list(r, s);
  } else {
    Waypoint w;
    w.position = r.vec3("position", initial_com(s), -1e4, 1e4);
    w.quaternion = unit_quaternion(r, "quaternion", s.load.quaternion);
    ref.waypoints.push_back(w);
  }
  for (const char* k : {"position", "quaternion", "waypoints", "file", "circle", "figure_eight", "interpolation"}) r.take(k);
  r.finish();
}

}  // namespace cablesim::scenario
