#include "sim/run_summary.h"

#include "sim/json.h"

namespace cablesim::sim {

namespace {

void errors(Json& j, const std::string& key, const ErrorSamples& e) {
  j.begin(key).num("initial", e.initial).num("t5", e.t5).num("t10", e.t10).num("final", e.final).end();
}

void run_figures(Json& j, const RunSummary& r) {
  j.str("status", status_name(r.status)).str("reason", r.reason).num("duration", r.duration);
  j.num("simulated_time", r.simulated_time).num("wall_time", r.wall_time);
  j.num("real_time_factor", r.real_time_factor());
  j.str("mujoco_version", r.mujoco_version);
  j.begin("warnings").num("total", r.warnings.total()).num("text", r.warnings.text);
  for (int w = 0; w < mjNWARNING; ++w) j.num(warning_name(w), r.warnings.by_type[w]);
  j.end();
  j.begin("memory").str("huge_pages", r.huge_pages ? platform::to_string(r.pages.status) : "off");
  j.num("huge_page_mb", r.pages.huge_bytes / 1048576.0);
  j.num("anonymous_mb", r.pages.anonymous_bytes / 1048576.0).end();
}

void tracking(Json& j, const TrackingSummary& t) {
  j.begin("tracking");
  errors(j, "position_error_m", t.position_error_m);
  errors(j, "attitude_error_deg", t.attitude_error_deg);
  j.num("max_speed_horizontal", t.max_speed_horizontal).num("max_speed_vertical", t.max_speed_vertical);
  j.num("time_to_20pct_s", t.time_to_20pct_s);
  if (t.moving) {
    const MovingTracking& m = *t.moving;
    j.begin("moving").num("position_rms_m", m.position_rms_m).num("position_max_m", m.position_max_m);
    j.num("attitude_rms_deg", m.attitude_rms_deg).num("attitude_max_deg", m.attitude_max_deg);
    j.num("lag_s", m.lag_s).num("after_stop_position_max_m", m.after_stop_position_max_m).end();
  }
  j.end();
}

void constraints(Json& j, const ConstraintSummary& c) {
  j.begin("constraints");
  j.num("tension_min_N", c.tension_min_N).num("tension_max_N", c.tension_max_N);
  j.num("thrust_min_N", c.thrust_min_N).num("thrust_max_N", c.thrust_max_N);
  j.num("s_z_max", c.s_z_max).num("sigma_max_N", c.sigma_max_N).num("distance_min_m", c.distance_min_m);
  j.num("violation_fraction", c.violation_fraction);
  j.num("slack_events", c.slack_events).num("slack_time_s", c.slack_time_s);
  j.num("slack_longest_s", c.slack_longest_s).num("slack_depth_max_m", c.slack_depth_max_m);
  j.num("margin_min", c.margin_min);
  j.begin("violated");
  for (int k = 0; k < kLimits; ++k) j.boolean(limit_name(static_cast<Limit>(k)), c.violated[k]);
  j.end().end();
}

void nmpc_figures(Json& j, long solves, const NmpcSummary& n) {
  j.begin("nmpc").num("solves", static_cast<double>(solves));
  j.begin("time_ms").num("median", n.time_median_ms).num("p99", n.time_p99_ms).num("max", n.time_max_ms).end();
  // the statuses that occurred
  j.begin("status_counts");
  for (int k = 0; k < static_cast<int>(n.status_counts.size()); ++k) {
    if (n.status_counts[k]) j.num(nmpc::to_string(static_cast<nmpc::SolveStatus>(k)), n.status_counts[k]);
  }
  j.end().num("fallbacks", n.fallbacks).end();
}

void disturbances(Json& j, long solves, const DisturbanceSummary& d) {
  j.begin("disturbances");
  j.boolean("nmpc_model_mismatch", d.nmpc_model_mismatch);
  j.num("wind_speed_mean", d.wind_speed_mean);
  j.num("wind_speed_max", d.wind_speed_max);
  j.num("actuator_fault_time", d.actuator_fault_time);
  if (d.closed_loop) {
    j.num("measurement_delay", d.closed_loop->measurement_delay);
    j.num("skipped_updates", static_cast<double>(d.closed_loop->skipped_updates));
    j.num("nmpc_updates", static_cast<double>(solves));
  }
  j.end();
}

void quantiles(Json& j, const char* name, const Quantiles& q) {
  j.begin(name).num("median", q.median).num("p99", q.p99).num("max", q.max).end();
}

void timing(Json& j, const TimingSummary& t) {
  j.begin("timing").str("mode", t.mode).num("cpu_scale", t.cpu_scale);
  j.num("steps", static_cast<double>(t.steps)).num("overruns", static_cast<double>(t.overruns));
  j.num("skipped_ticks", static_cast<double>(t.skipped_ticks)).num("effective_rate_hz", t.effective_rate_hz);
  quantiles(j, "compute_ms", t.compute_ms);
  quantiles(j, "cpu_ms", t.cpu_ms);
  quantiles(j, "model_ms", t.model_ms);
  j.end();
}

void controller_figures(Json& j, const ControllerSummary& c) {
  j.begin("controller").str("name", c.name).num("steps", static_cast<double>(c.steps));
  j.begin("step_cpu_ms").num("median", c.step_cpu_median_ms).num("p99", c.step_cpu_p99_ms);
  j.num("max", c.step_cpu_max_ms).end().end();
}

}  // namespace

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::crashed: return "crashed";
    case RunStatus::diverged: return "diverged";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::io_error: return "io_error";
  }
  return "error";
}

const char* limit_name(Limit l) {
  static const char* names[] = {"tension", "thrust", "s_z", "sigma", "distance"};
  return names[static_cast<int>(l)];
}

std::string summary_json(const RunSummary& r) {
  Json j;
  j.begin();
  run_figures(j, r);
  tracking(j, r.tracking);
  constraints(j, r.constraints);
  nmpc_figures(j, r.nmpc_solves, r.nmpc);
  controller_figures(j, r.controller);
  if (r.disturbances) disturbances(j, r.nmpc_solves, *r.disturbances);
  if (r.timing) timing(j, *r.timing);
  j.end();
  return j.text();
}

}  // namespace cablesim::sim
