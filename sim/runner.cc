#include "sim/runner.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <memory>
#include <fstream>
#include <vector>

#include "bridge/bridge.h"
#include "bridge/metrics.h"
#include "disturbances/actuators.h"
#include "disturbances/wind.h"
#include "platform/huge_pages.h"
#include "sim/closed_loop.h"
#include "sim/csv_log.h"
#include "sim/json.h"
#include "sim/run_metrics.h"

namespace cablesim::sim {

namespace {

std::vector<std::string> log_columns(const mjModel* m, const models::ModelIndex& ix) {
  std::vector<std::string> c{"t"};
  static const char* body_fields[] = {"px", "py", "pz", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz"};
  for (int b = 1; b < m->nbody; ++b) {
    for (const char* f : body_fields) c.push_back(std::string(mj_id2name(m, mjOBJ_BODY, b)) + "_" + f);
  }
  for (int i = 0; i < ix.n_uavs(); ++i) {
    c.push_back("cable" + std::to_string(i) + "_length");
    c.push_back("cable" + std::to_string(i) + "_tension");
  }
  for (int i = 0; i < ix.n_uavs(); ++i) {
    for (int k = 0; k < 4; ++k) c.push_back("uav" + std::to_string(i) + "_rotor" + std::to_string(k));
  }
  // truth metrics and the reference
  for (const char* f : {"ref_px", "ref_py", "ref_pz", "ref_qw", "ref_qx", "ref_qy", "ref_qz"}) c.push_back(f);
  for (int i = 0; i < ix.n_uavs(); ++i) {
    const std::string u = std::to_string(i);
    c.push_back("uav" + u + "_thrust");
    c.push_back("cable" + u + "_sz");
    c.push_back("cable" + u + "_sigma");
  }
  for (int i = 0; i < ix.n_uavs(); ++i) {
    for (int j = 0; j < ix.n_uavs(); ++j) {
      if (i != j) c.push_back("dist_" + std::to_string(i) + "_" + std::to_string(j));
    }
  }
  for (const char* f : {"dist_min", "pos_err", "att_err_deg", "margin_min"}) c.push_back(f);
  // the wind MuJoCo's fluid forces saw (disturbances.aerodynamics)
  for (const char* f : {"wind_x", "wind_y", "wind_z"}) c.push_back(f);
  return c;
}

void fill_log_row(const mjModel* m, const mjData* d, const models::ModelIndex& ix, const bridge::Truth& truth,
                  const PoseRef& ref, double margin, std::vector<double>& row) {
  size_t k = 0;
  row[k++] = d->time;
  for (int b = 1; b < m->nbody; ++b) {
    for (int j = 0; j < 3; ++j) row[k++] = d->xpos[3 * b + j];
    for (int j = 0; j < 4; ++j) row[k++] = d->xquat[4 * b + j];
    mjtNum vel[6];
    mj_objectVelocity(m, d, mjOBJ_XBODY, b, vel, 0);
    for (int j = 0; j < 3; ++j) row[k++] = vel[3 + j];
    for (int j = 0; j < 3; ++j) row[k++] = vel[j];
  }
  for (int i = 0; i < ix.n_uavs(); ++i) {
    row[k++] = ix.cable_kind == models::CableKind::rope ? models::cable_span(d, ix, i)
                                                         : d->ten_length[ix.cable_tendon[i]];
    row[k++] = models::cable_tension(d, ix, i);
  }
  for (int i = 0; i < ix.n_uavs(); ++i) {
    for (int r = 0; r < 4; ++r) row[k++] = d->actuator_force[ix.rotor[i][r]];
  }
  for (int j = 0; j < 3; ++j) row[k++] = ref.p[j];
  for (int j = 0; j < 4; ++j) row[k++] = ref.q[j];
  const int n = ix.n_uavs();
  for (int i = 0; i < n; ++i) {
    row[k++] = truth.thrust[i];
    row[k++] = truth.s_z[i];
    row[k++] = truth.sigma[i];
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j) row[k++] = truth.distance[i * n + j];
    }
  }
  row[k++] = truth.distance_min;
  row[k++] = truth.position_error;
  row[k++] = truth.attitude_error * 180.0 / 3.14159265358979323846;
  row[k++] = margin;
  for (int j = 0; j < 3; ++j) row[k++] = m->opt.wind[j];
}

// what the disturbances did over the run (summary.json "disturbances")
struct DisturbanceRecord {
  long steps = 0;
  double wind_speed_sum = 0, wind_speed_max = 0;
  long degraded_steps = 0;  // steps with a rotor below full effectiveness
  void add(const mjModel* m, int degraded_rotors) {
    const double* w = m->opt.wind;
    const double speed = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    ++steps;
    wind_speed_sum += speed;
    wind_speed_max = std::max(wind_speed_max, speed);
    degraded_steps += degraded_rotors > 0;
  }
};

std::vector<std::string> nmpc_columns() {
  return {"t", "apply_t", "status", "fallback", "sqp_iterations", "qp_iterations", "kkt_residual",
          "max_violation", "cost", "prepare_ms", "feedback_ms", "qp_ms", "step_length", "restarted"};
}

std::vector<std::string> prediction_columns(int n) {
  std::vector<std::string> c{"t", "k", "load_px", "load_py", "load_pz"};
  for (int i = 0; i < n; ++i) {
    for (const char* f : {"_px", "_py", "_pz"}) c.push_back("uav" + std::to_string(i) + f);
  }
  return c;
}

// the load or a UAV touching the floor, or two UAVs touching
bool crashed(const mjModel* m, const mjData* d, const models::ModelIndex& ix, std::string& why) {
  for (int c = 0; c < d->ncon; ++c) {
    const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
    if (ix.floor_geom >= 0 && (g1 == ix.floor_geom || g2 == ix.floor_geom)) {
      why = std::string("'") + mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g1 == ix.floor_geom ? g2 : g1]) + "' hit the floor";
      return true;
    }
    const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
    bool u1 = false, u2 = false;
    for (int b : ix.uav_body) {
      u1 |= b == b1;
      u2 |= b == b2;
    }
    if (u1 && u2) {
      why = std::string("'") + mj_id2name(m, mjOBJ_BODY, b1) + "' and '" + mj_id2name(m, mjOBJ_BODY, b2) + "' collided";
      return true;
    }
  }
  return false;
}

void progress(double t, double total, bool done) {
  const int width = 40;
  const int filled = static_cast<int>(width * std::min(1.0, t / total));
  std::fprintf(stderr, "\r[%.*s%*s] %5.1f / %.1f s", filled, "########################################",
               width - filled, "", t, total);
  if (done) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::crashed: return "crashed";
    case RunStatus::diverged: return "diverged";
    case RunStatus::interrupted: return "interrupted";
  }
  return "error";
}

RunResult run_scenario(const scenario::Scenario& s, const RunOptions& opt) {
  namespace fs = std::filesystem;
  const auto wall0 = std::chrono::steady_clock::now();
  fs::create_directories(opt.out_dir);
  const fs::path dir(opt.out_dir);
  write_file_atomic((dir / "scenario.yaml").string(), scenario::to_yaml(s));

  Physics phys(s);
  write_file_atomic((dir / "model.xml").string(), phys.xml());
  const mjModel* m = phys.model();
  mjData* d = phys.data();
  const auto& ix = phys.index();

  // logs: all columns and rows preallocated here
  CsvLog log((dir / "log.csv").string(), log_columns(m, ix));
  std::vector<std::string> qcols{"t"};
  for (int i = 0; i < m->nq; ++i) qcols.push_back("qpos" + std::to_string(i));
  CsvLog qlog((dir / "qpos.csv").string(), qcols);
  std::vector<double> row(log.columns()), qrow(qlog.columns());

  // how the UAVs fly: the closed loop, or the open-loop hover stand-in
  std::unique_ptr<ClosedLoop> loop;
  std::unique_ptr<CsvLog> nlog, plog;
  std::vector<double> nrow, prow;
  if (s.controller == scenario::ControllerKind::nmpc) {
    loop = std::make_unique<ClosedLoop>(s, phys);
    nlog = std::make_unique<CsvLog>((dir / "nmpc.csv").string(), nmpc_columns());
    plog = std::make_unique<CsvLog>((dir / "prediction.csv").string(), prediction_columns(ix.n_uavs()));
    nrow.resize(nlog->columns());
    prow.resize(plog->columns());
  } else {
    const std::vector<double> thrust = scenario::hover_thrusts(s);
    for (int i = 0; i < ix.n_uavs(); ++i) {
      for (int k = 0; k < 4; ++k) d->ctrl[ix.rotor[i][k]] = thrust[i] / 4;
    }
  }
  // the truth is measured apart from the controllers' view of it
  const bridge::Bridge truth_bridge(m, ix, s);
  bridge::Measurement truth_meas = truth_bridge.make_measurement();
  const bridge::TruthMetrics truth_metrics(ix);
  bridge::Truth truth = truth_metrics.make_truth();
  RunMetrics metrics(s);
  const ReferenceTrajectory reference(s.reference);
  // unmodelled dynamics acting on the truth: wind, actuator faults
  disturbances::Wind wind(s.disturbances.aerodynamics, s.seed, s.physics.timestep);
  disturbances::ActuatorFaults faults(s.disturbances.actuators, ix);
  DisturbanceRecord drec;
  const long pred_every = std::max(1L, std::lround(s.nmpc.rate / s.log.rate));
  long solves = 0;

  // the loop's memory is all allocated: the NMPC's sweeps over the horizon
  // then miss the TLB less
  RunResult res;
  if (opt.huge_pages) res.pages = platform::use_huge_pages();
  const long steps = std::lround(s.duration / s.physics.timestep);
  const long log_every = std::max(1L, std::lround(1.0 / (s.log.rate * s.physics.timestep)));
  const bool bar = opt.progress && isatty(STDERR_FILENO);
  const long bar_every = std::max(1L, steps / 200);
  for (long k = 0; k <= steps; ++k) {
    if (wind.varies()) {
      const Vec3& w = wind.step(d->time);
      phys.set_wind(w[0], w[1], w[2]);
    }
    StepStatus st = phys.forward();
    if (st == StepStatus::ok) {
      // new commands from the closed loop (the hover commands were set before
      // the first step), then the actuator faults between them and the motors
      const bool fresh = loop ? loop->step(d) : k == 0;
      const bool faulted = faults.apply(d->time, fresh, d);
      if ((loop && fresh) || faulted) st = phys.refresh_acceleration();
    }
    if (st != StepStatus::ok) {
      res.status = RunStatus::diverged;
      res.reason = "non-finite state or acceleration at t = " + std::to_string(d->time) + " s";
      break;
    }
    // truth metrics of this instant
    truth_bridge.measure(d, truth_meas);
    const PoseRef ref = reference.at(d->time);
    truth_metrics.compute(d, truth_meas, ref.p, ref.q, truth);
    metrics.add(d->time, truth, truth_meas.load.v);
    drec.add(m, faults.degraded_rotors());
    if (const SolveRecord* sr = loop ? loop->new_solve() : nullptr) {
      metrics.add_solve(sr->stats);
      const auto& t = sr->stats;
      const double vals[] = {sr->t, sr->apply_t, static_cast<double>(t.status), static_cast<double>(t.fallback),
                             static_cast<double>(t.sqp_iterations), static_cast<double>(t.qp_iterations),
                             t.kkt_residual, t.max_violation, t.cost, 1e3 * t.prepare_time_s,
                             1e3 * t.feedback_time_s, 1e3 * t.qp_time_s, t.step_length,
                             static_cast<double>(t.restarted)};
      nlog->row(vals, std::size(vals));
      // the predicted paths, at the log rate
      if (solves++ % pred_every == 0) {
        const auto& nm = loop->nmpc();
        for (int node = 0; node <= nm.nodes(); ++node) {
          size_t c = 0;
          prow[c++] = sr->t;
          prow[c++] = node;
          for (int j = 0; j < 3; ++j) prow[c++] = nm.state(node)[j];
          for (int i = 0; i < ix.n_uavs(); ++i) {
            for (int j = 0; j < 3; ++j) prow[c++] = nm.uav_reference(i, node).p[j];
          }
          plog->row(prow.data(), prow.size());
        }
      }
    }
    if (k % log_every == 0) {
      fill_log_row(m, d, ix, truth, ref, metrics.last_margin(), row);
      log.row(row.data(), row.size());
      qrow[0] = d->time;
      for (int i = 0; i < m->nq; ++i) qrow[1 + i] = d->qpos[i];
      qlog.row(qrow.data(), qrow.size());
      log.flush();
      qlog.flush();
      if (nlog) {
        nlog->flush();
        plog->flush();
      }
    }
    if (crashed(m, d, ix, res.reason)) {
      res.status = RunStatus::crashed;
      break;
    }
    if (k == steps) break;
    if (opt.stop && opt.stop->load()) {
      res.status = RunStatus::interrupted;
      res.reason = "interrupted at t = " + std::to_string(d->time) + " s";
      break;
    }
    if (phys.integrate() != StepStatus::ok) {
      res.status = RunStatus::diverged;
      res.reason = "non-finite state after integration at t = " + std::to_string(d->time) + " s";
      break;
    }
    if (bar && k % bar_every == 0) progress(d->time, s.duration, false);
  }
  if (bar) progress(d->time, s.duration, true);
  log.flush();
  qlog.flush();
  if (nlog) {
    nlog->flush();
    plog->flush();
  }

  res.simulated_time = d->time;
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.warnings = phys.warnings();
  res.nmpc_solves = metrics.solves();
  res.nmpc_failures = metrics.failed_solves();

  Json j;
  j.begin().str("status", status_name(res.status)).str("reason", res.reason).num("duration", s.duration);
  j.num("simulated_time", res.simulated_time).num("wall_time", res.wall_time);
  j.num("real_time_factor", res.wall_time > 0 ? res.simulated_time / res.wall_time : 0);
  j.str("mujoco_version", mj_versionString());
  j.begin("warnings").num("total", res.warnings.total()).num("text", res.warnings.text);
  for (int w = 0; w < mjNWARNING; ++w) j.num(warning_name(w), res.warnings.by_type[w]);
  j.end();
  j.begin("memory").str("huge_pages", opt.huge_pages ? platform::to_string(res.pages.status) : "off");
  j.num("huge_page_mb", res.pages.huge_bytes / 1048576.0);
  j.num("anonymous_mb", res.pages.anonymous_bytes / 1048576.0).end();
  metrics.write(j);
  if (s.disturbances.any() || s.nmpc.model.any()) {
    j.begin("disturbances");
    j.boolean("nmpc_model_mismatch", s.nmpc.model.any());
    j.num("wind_speed_mean", drec.steps ? drec.wind_speed_sum / drec.steps : 0.0);
    j.num("wind_speed_max", drec.wind_speed_max);
    j.num("actuator_fault_time", drec.degraded_steps * s.physics.timestep);
    if (loop) {
      j.num("measurement_delay", loop->sensors().delay());
      j.num("skipped_updates", static_cast<double>(loop->skipped_updates()));
      j.num("nmpc_updates", static_cast<double>(solves));
    }
    j.end();
  }
  j.end();
  write_file_atomic((dir / "summary.json").string(), j.text());
  return res;
}

}  // namespace cablesim::sim
