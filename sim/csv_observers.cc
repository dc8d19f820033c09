#include "sim/csv_observers.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace cablesim::sim {

namespace {

std::string to_part(const char* s) { return s; }
std::string to_part(int i) { return std::to_string(i); }

// a column name made of parts (strings, indices), built only for the header
template <class... Parts>
auto name(Parts... parts) {
  return [=] { return (std::string() + ... + to_part(parts)); };
}

// a fixed column name
auto fixed(const char* s) {
  return [s] { return std::string(s); };
}

std::filesystem::path file(const RunContext& c, const char* name) { return c.dir / name; }

}  // namespace

template <class Out>
void LogCsv::describe(const StepView& v, Out& out) const {
  const mjModel* m = v.m;
  const mjData* d = v.d;
  const models::ModelIndex& ix = *ix_;
  const bridge::Truth& truth = *v.truth;
  out(fixed("t"), d->time);
  static const char* pos[] = {"_px", "_py", "_pz"}, *quat[] = {"_qw", "_qx", "_qy", "_qz"};
  static const char* vel[] = {"_vx", "_vy", "_vz"}, *rate[] = {"_wx", "_wy", "_wz"};
  for (int b = 1; b < m->nbody; ++b) {
    const char* body = mj_id2name(m, mjOBJ_BODY, b);
    for (int j = 0; j < 3; ++j) out(name(body, pos[j]), d->xpos[3 * b + j]);
    for (int j = 0; j < 4; ++j) out(name(body, quat[j]), d->xquat[4 * b + j]);
    // mj_objectVelocity: angular then linear
    mjtNum w[6];
    mj_objectVelocity(m, d, mjOBJ_XBODY, b, w, 0);
    for (int j = 0; j < 3; ++j) out(name(body, vel[j]), w[3 + j]);
    for (int j = 0; j < 3; ++j) out(name(body, rate[j]), w[j]);
  }
  const int n = ix.n_uavs();
  for (int i = 0; i < n; ++i) {
    const bool rope = ix.cable_kind == models::CableKind::rope;
    out(name("cable", i, "_length"), rope ? models::cable_span(d, ix, i) : d->ten_length[ix.cable_tendon[i]]);
    out(name("cable", i, "_tension"), models::cable_tension(d, ix, i));
  }
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < 4; ++r) out(name("uav", i, "_rotor", r), d->actuator_force[ix.rotor[i][r]]);
  }
  // the reference, then the truth metrics
  static const char* ref_p[] = {"ref_px", "ref_py", "ref_pz"}, *ref_q[] = {"ref_qw", "ref_qx", "ref_qy", "ref_qz"};
  for (int j = 0; j < 3; ++j) out(fixed(ref_p[j]), v.ref.p[j]);
  for (int j = 0; j < 4; ++j) out(fixed(ref_q[j]), v.ref.q[j]);
  for (int i = 0; i < n; ++i) {
    out(name("uav", i, "_thrust"), truth.thrust[i]);
    out(name("cable", i, "_sz"), truth.s_z[i]);
    out(name("cable", i, "_sigma"), truth.sigma[i]);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j) out(name("dist_", i, "_", j), truth.distance[i * n + j]);
    }
  }
  out(fixed("dist_min"), truth.distance_min);
  out(fixed("pos_err"), truth.position_error);
  out(fixed("att_err_deg"), truth.attitude_error * 180.0 / 3.14159265358979323846);
  out(fixed("margin_min"), metrics_.last_margin());
  // the wind MuJoCo's fluid forces saw (disturbances.aerodynamics)
  static const char* wind[] = {"wind_x", "wind_y", "wind_z"};
  for (int j = 0; j < 3; ++j) out(fixed(wind[j]), m->opt.wind[j]);
}

void LogCsv::on_start(const RunContext& c) {
  ix_ = &c.physics.index();
  log_ = std::make_unique<CsvLog>(file(c, "log.csv").string(),
                                  csv_columns([&](auto& out) { describe(c.initial, out); }));
}

void LogCsv::on_log(const StepView& v) {
  log_->write([&](auto& out) { describe(v, out); });
}

template <class Out>
void QposCsv::describe(const mjData* d, Out& out) const {
  out(fixed("t"), d->time);
  for (int i = 0; i < nq_; ++i) out(name("qpos", i), d->qpos[i]);
}

void QposCsv::on_start(const RunContext& c) {
  nq_ = c.physics.model()->nq;
  log_ = std::make_unique<CsvLog>(file(c, "qpos.csv").string(),
                                  csv_columns([&](auto& out) { describe(c.initial.d, out); }));
}

void QposCsv::on_log(const StepView& v) {
  log_->write([&](auto& out) { describe(v.d, out); });
}

template <class Out>
void NmpcCsv::describe(const SolveRecord& r, Out& out) {
  const nmpc::SolveStats& t = r.stats;
  out(fixed("t"), r.t);
  out(fixed("apply_t"), r.apply_t);
  out(fixed("status"), static_cast<double>(t.status));
  out(fixed("fallback"), static_cast<double>(t.fallback));
  out(fixed("sqp_iterations"), static_cast<double>(t.sqp_iterations));
  out(fixed("qp_iterations"), static_cast<double>(t.qp_iterations));
  out(fixed("kkt_residual"), t.kkt_residual);
  out(fixed("max_violation"), t.max_violation);
  out(fixed("cost"), t.cost);
  out(fixed("prepare_ms"), 1e3 * t.prepare_time_s);
  out(fixed("feedback_ms"), 1e3 * t.feedback_time_s);
  out(fixed("qp_ms"), 1e3 * t.qp_time_s);
  out(fixed("step_length"), t.step_length);
  out(fixed("restarted"), static_cast<double>(t.restarted));
  out(fixed("start_t"), r.start_t);
  out(fixed("end_t"), r.end_t);
  out(fixed("compute_ms"), 1e3 * r.compute_s);
  out(fixed("cpu_ms"), 1e3 * r.cpu_s);
  out(fixed("model_ms"), 1e3 * r.model_s);
}

void NmpcCsv::on_start(const RunContext& c) {
  log_ = std::make_unique<CsvLog>(file(c, "nmpc.csv").string(),
                                  csv_columns([](auto& out) { describe(SolveRecord{}, out); }));
}

void NmpcCsv::on_solve(const SolveRecord& r) {
  log_->write([&](auto& out) { describe(r, out); });
}

template <class Out>
void PredictionCsv::describe(double t, int node, Out& out) const {
  const nmpc::Nmpc& nm = *loop_->nmpc();
  static const char* load[] = {"load_px", "load_py", "load_pz"}, *uav[] = {"_px", "_py", "_pz"};
  out(fixed("t"), t);
  out(fixed("k"), node);
  for (int j = 0; j < 3; ++j) out(fixed(load[j]), nm.state(node)[j]);
  for (int i = 0; i < n_uavs_; ++i) {
    for (int j = 0; j < 3; ++j) out(name("uav", i, uav[j]), nm.uav_reference(i, node).p[j]);
  }
}

void PredictionCsv::on_start(const RunContext& c) {
  loop_ = c.loop;
  n_uavs_ = c.physics.index().n_uavs();
  every_ = std::max(1L, std::lround(c.scenario.nmpc.rate / c.scenario.log.rate));
  log_ = std::make_unique<CsvLog>(file(c, "prediction.csv").string(),
                                  csv_columns([&](auto& out) { describe(0.0, 0, out); }));
}

void PredictionCsv::on_solve(const SolveRecord& r) {
  if (solves_++ % every_ != 0) return;
  for (int node = 0; node <= loop_->nmpc()->nodes(); ++node) {
    log_->write([&](auto& out) { describe(r.t, node, out); });
  }
}

}  // namespace cablesim::sim
