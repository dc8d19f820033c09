#include "pyctl/convert.h"

#include <pybind11/numpy.h>

#include <cmath>

#include "scenarios/keys.h"
#include "sim/adapters.h"

namespace cablesim::pyctl {

namespace {

using Array = py::array_t<double>;

// a (rows, cols) array filled row by row by fill(row, pointer to its cols)
template <class F>
Array rows(long n, long cols, F&& fill) {
  Array a({n, cols});
  double* p = a.mutable_data();
  for (long i = 0; i < n; ++i) fill(i, p + i * cols);
  return a;
}

template <class V>
Array vec(const V& v) {
  Array a(static_cast<long>(v.size()));
  for (long k = 0; k < static_cast<long>(v.size()); ++k) a.mutable_data()[k] = v[k];
  return a;
}

template <class V>
void put(double* p, const V& v) {
  for (long k = 0; k < static_cast<long>(v.size()); ++k) p[k] = v[k];
}

// the measured load, cables and UAVs into o
void add_measurement(py::dict& o, const bridge::Measurement& m) {
  const long n = static_cast<long>(m.uavs.size());
  o["load_p"] = vec(m.load.p);
  o["load_v"] = vec(m.load.v);
  o["load_q"] = vec(m.load.q);
  o["load_omega"] = vec(m.load.omega);
  o["cable_s"] = rows(n, 3, [&](long i, double* p) { put(p, m.cables[i].s); });
  o["cable_r"] = rows(n, 3, [&](long i, double* p) { put(p, m.cables[i].r); });
  o["cable_rdot"] = rows(n, 3, [&](long i, double* p) { put(p, m.cables[i].r_dot); });
  o["uav_p"] = rows(n, 3, [&](long i, double* p) { put(p, m.uavs[i].p); });
  o["uav_v"] = rows(n, 3, [&](long i, double* p) { put(p, m.uavs[i].v); });
  o["uav_q"] = rows(n, 4, [&](long i, double* p) { put(p, m.uavs[i].q); });
  o["uav_omega"] = rows(n, 3, [&](long i, double* p) { put(p, m.uavs[i].omega); });
}

// the reference over the preview window into o
void add_reference(py::dict& o, const sim::ReferenceTrajectory& ref, double t, const scenario::PythonSpec& spec) {
  const long m = spec.preview;
  Array tt(m);
  Array p({m, 3L}), q({m, 4L}), v({m, 3L}), a({m, 3L}), w({m, 3L}), wdot({m, 3L});
  for (long k = 0; k < m; ++k) {
    const double tk = t + static_cast<double>(k) * spec.preview_dt;
    const sim::PoseRef r = ref.at(tk);
    tt.mutable_data()[k] = tk;
    put(p.mutable_data() + 3 * k, r.p);
    put(q.mutable_data() + 4 * k, r.q);
    put(v.mutable_data() + 3 * k, r.v);
    put(a.mutable_data() + 3 * k, r.a);
    put(w.mutable_data() + 3 * k, r.w);
    put(wdot.mutable_data() + 3 * k, r.wdot);
  }
  o["ref_t"] = tt;
  o["ref_p"] = p;
  o["ref_q"] = q;
  o["ref_v"] = v;
  o["ref_a"] = a;
  o["ref_w"] = w;
  o["ref_wdot"] = wdot;
}

const char* columns_text(scenario::CommandKind mode) {
  return mode == scenario::CommandKind::position ? "position mode: p, v, a, cable_force"
                                                   : "attitude mode: thrust, q (w x y z), omega";
}

// one row of a command in its mode into c; false if its quaternion is zero
bool read_row(const double* r, long stride, scenario::CommandKind mode, sim::CommandNode& c) {
  auto at = [&](int j) { return r[j * stride]; };
  if (mode == scenario::CommandKind::position) {
    c.p = Vec3(at(0), at(1), at(2));
    c.v = Vec3(at(3), at(4), at(5));
    c.a = Vec3(at(6), at(7), at(8));
    c.cable_force = Vec3(at(9), at(10), at(11));
    return true;
  }
  c.thrust = at(0);
  const Vec4 q(at(1), at(2), at(3), at(4));
  if (q.norm() < 1e-9) return false;
  c.q = q / q.norm();
  c.omega = Vec3(at(5), at(6), at(7));
  return true;
}

}  // namespace

py::dict observation(const sim::ControlInput& in, const scenario::PythonSpec& spec, long step) {
  py::dict o;
  o["t"] = in.t;
  o["step"] = step;
  add_measurement(o, *in.meas);
  add_reference(o, *in.reference, in.t, spec);
  return o;
}

int command_columns(scenario::CommandKind mode) { return mode == scenario::CommandKind::position ? 12 : 8; }

py::dict controller_info(const scenario::Scenario& s) {
  const nmpc::ModelParams m = sim::nmpc_params(s).model;
  const long n = static_cast<long>(s.uavs.size());
  py::dict d;
  d["uavs"] = n;
  d["rate"] = s.python.rate;
  d["mode"] = scenario::kCommandKinds(s.python.mode);
  d["columns"] = command_columns(s.python.mode);
  d["delay"] = s.python.delay;
  d["preview"] = s.python.preview;
  d["preview_dt"] = s.python.preview_dt;
  d["timestep"] = s.physics.timestep;
  d["duration"] = s.duration;
  d["load_mass"] = m.load_mass;
  d["load_inertia"] = vec(Vec3(m.load_inertia.diagonal()));
  d["gravity"] = vec(m.gravity);
  d["uav_mass"] = vec(m.uav_mass);
  d["cable_length"] = vec(m.cable_length);
  d["attach"] = rows(n, 3, [&](long i, double* p) { put(p, m.attach[i]); });
  std::vector<double> heading;
  for (const auto& u : s.uavs) heading.push_back(u.heading);
  d["heading"] = vec(heading);
  return d;
}

std::string read_command(py::handle cmd, scenario::CommandKind mode, std::vector<sim::CommandNode>& out) {
  const long n = static_cast<long>(out.size()), cols = command_columns(mode);
  // (the message only where the command is wrong: nothing allocated on a good one)
  const auto want = [&] {
    return "a float64 array of shape (" + std::to_string(n) + ", " + std::to_string(cols) + ") (" +
           columns_text(mode) + " per UAV)";
  };
  if (!py::isinstance<py::array>(cmd))
    return "the command is a " + std::string(py::str(cmd.get_type().attr("__name__"))) + ", expected " + want();
  const py::array a = py::reinterpret_borrow<py::array>(cmd);
  if (!a.dtype().is(py::dtype::of<double>()))
    return "the command's dtype is " + std::string(py::str(a.dtype())) + ", expected " + want();
  if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != cols) {
    std::string shape = "(";
    for (long k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    return "the command's shape is " + shape + (a.ndim() == 1 ? ",)" : ")") + ", expected " + want();
  }
  const auto* base = static_cast<const char*>(a.data());
  const long rs = a.strides(0), cs = a.strides(1);
  if (cs % static_cast<long>(sizeof(double)) != 0 || rs % static_cast<long>(sizeof(double)) != 0)
    return "the command's columns are not aligned";
  for (long i = 0; i < n; ++i) {
    for (long j = 0; j < cols; ++j) {
      const double x = *reinterpret_cast<const double*>(base + i * rs + j * cs);
      if (!std::isfinite(x))
        return "the command of UAV " + std::to_string(i) + " is not finite (column " + std::to_string(j) + ": " +
               std::to_string(x) + ")";
    }
  }
  for (long i = 0; i < n; ++i) {
    const auto* r = reinterpret_cast<const double*>(base + i * rs);
    if (!read_row(r, cs / static_cast<long>(sizeof(double)), mode, out[i]))
      return "the command of UAV " + std::to_string(i) + " has a zero quaternion";
  }
  return "";
}

}  // namespace cablesim::pyctl
