// the scenario's plain settings as the NMPC's and inner loops' parameters,
// and those libraries' checks reported where the scenario set them.
#include <gtest/gtest.h>

#include <string>

#include "sim/adapters.h"

using namespace cablesim;

namespace {

const char* kBase = R"(name: t
duration: 2.0
uavs: {ring: {count: 3, radius: 0.5, height: 0.1}}
)";

scenario::ScenarioError check_error(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    sim::check(scenario::load_string(yaml, "s.yaml", sets));
  } catch (const scenario::ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "the checks passed but should not";
  return scenario::ScenarioError("", 0, 0, "", "");
}

}  // namespace

TEST(Adapters, TheScenariosDefaultsAreTheLibrariesDefaults) {
  const scenario::Scenario s = scenario::load_string(kBase, "s.yaml");
  const nmpc::NmpcParams p = sim::nmpc_params(s);
  const nmpc::NmpcParams d;
  EXPECT_EQ(p.horizon, d.horizon);
  EXPECT_EQ(p.nodes, d.nodes);
  const auto& w = p.weights;
  EXPECT_EQ(w.p, d.weights.p);
  EXPECT_EQ(w.v, d.weights.v);
  EXPECT_EQ(w.q, d.weights.q);
  EXPECT_EQ(w.w, d.weights.w);
  EXPECT_EQ(w.s, d.weights.s);
  EXPECT_EQ(w.r, d.weights.r);
  EXPECT_EQ(w.rdot, d.weights.rdot);
  EXPECT_EQ(w.c, d.weights.c);
  EXPECT_EQ(w.t, d.weights.t);
  const auto& k = p.constraints;
  const auto& dk = d.constraints;
  EXPECT_EQ(k.tension.min, dk.tension.min);
  EXPECT_EQ(k.tension.max, dk.tension.max);
  EXPECT_EQ(k.thrust.min, dk.thrust.min);
  EXPECT_EQ(k.thrust.max, dk.thrust.max);
  EXPECT_EQ(k.cable_z.s_z_max, dk.cable_z.s_z_max);
  EXPECT_EQ(k.sigma.sigma_max, dk.sigma.sigma_max);
  EXPECT_EQ(k.distance.min_distance, dk.distance.min_distance);
  EXPECT_EQ(k.cable_jerk.max, dk.cable_jerk.max);
  EXPECT_EQ(k.state_free_time, dk.state_free_time);
  EXPECT_EQ(k.tension_rate.enabled, dk.tension_rate.enabled);
  EXPECT_EQ(k.tension.slack.l1, dk.tension.slack.l1);
  EXPECT_EQ(k.tension.slack.quadratic, dk.tension.slack.quadratic);
  const auto& o = p.solver;
  const auto& dO = d.solver;
  EXPECT_EQ(o.mode, dO.mode);
  EXPECT_EQ(o.max_iterations, dO.max_iterations);
  EXPECT_EQ(o.tol_kkt, dO.tol_kkt);
  EXPECT_EQ(o.rk4_substeps, dO.rk4_substeps);
  EXPECT_EQ(o.qp_max_iterations, dO.qp_max_iterations);
  EXPECT_EQ(o.qp_tol, dO.qp_tol);
  EXPECT_EQ(o.qp_warm_start, dO.qp_warm_start);
  EXPECT_EQ(o.fallback_steps, dO.fallback_steps);
  EXPECT_EQ(o.barrier_min, dO.barrier_min);
  EXPECT_EQ(o.restart_step, dO.restart_step);
  EXPECT_EQ(o.newton_steps, dO.newton_steps);
  EXPECT_EQ(o.restart_floor, dO.restart_floor);
  EXPECT_EQ(o.restart_iterations, dO.restart_iterations);
  // the inner loop's gains (its mode and tilt are the scenario's own choice)
  const controller::Params il = sim::inner_loop_params(s, 0);
  const controller::Gains g;
  EXPECT_EQ(il.gains.kx, g.kx);
  EXPECT_EQ(il.gains.kv, g.kv);
  EXPECT_EQ(il.gains.kR, g.kR);
  EXPECT_EQ(il.gains.kw, g.kw);
  EXPECT_EQ(il.mode, controller::Mode::attitude);
  EXPECT_NEAR(il.max_tilt, 60 * M_PI / 180, 1e-15);
}

TEST(Adapters, SettingsReachTheParameters) {
  const scenario::Scenario s = scenario::load_string(
      std::string(kBase) + "nmpc: {horizon: 1.5, nodes: 15, rate: 50, weights: {q: 300}, slack: {l1: 500},\n"
                           "  constraints: {s_z_max: false, tension: [6, 30], tension_rate_max: 250},\n"
                           "  solver: {mode: sqp}}\n"
                           "inner_loop: {mode: position, gains: {kx: 10}}\n",
      "s.yaml");
  const nmpc::NmpcParams p = sim::nmpc_params(s);
  EXPECT_EQ(p.horizon, 1.5);
  EXPECT_EQ(p.nodes, 15);
  EXPECT_EQ(p.weights.q, 300);
  EXPECT_EQ(p.constraints.sigma.slack.l1, 500);
  EXPECT_FALSE(p.constraints.cable_z.enabled);
  EXPECT_EQ(p.constraints.tension.min, 6);
  EXPECT_EQ(p.constraints.tension.max, 30);
  EXPECT_TRUE(p.constraints.tension_rate.enabled);
  EXPECT_EQ(p.constraints.tension_rate.max, 250);
  EXPECT_DOUBLE_EQ(p.constraints.tension_rate.period, 0.02);  // 1 / nmpc.rate
  EXPECT_EQ(p.solver.mode, nmpc::SolverMode::sqp);
  EXPECT_EQ(p.model.num_cables(), 3);
  const controller::Params il = sim::inner_loop_params(s, 2);
  EXPECT_EQ(il.mode, controller::Mode::position);
  EXPECT_EQ(il.gains.kx, 10);
}

TEST(Adapters, TheLoaderRefusesWhatTheLibrariesWouldAtTheKey) {
  // s_z_max must be in (-1, 0) for the NMPC: the scenario's range says so
  const scenario::ScenarioError e = check_error(std::string(kBase) + "nmpc:\n  constraints: {s_z_max: 0.5}\n");
  EXPECT_EQ(e.key, "nmpc.constraints.s_z_max");
  EXPECT_EQ(e.line, 5);
  EXPECT_EQ(check_error(std::string(kBase) + "limits: {sigma_max: 3}\n").key, "limits.sigma_max");
  EXPECT_EQ(check_error(std::string(kBase) + "inner_loop:\n  gains: {kR: 0}\n").key, "inner_loop.gains.kR");
  EXPECT_NO_THROW(sim::check(scenario::load_string(kBase, "s.yaml")));
}

TEST(Adapters, TheLibrariesChecksAreLocatedAtTheirSection) {
  // a scenario changed in code after loading: the libraries' own checks still
  // hold, reported at the section the value belongs to
  scenario::Scenario s = scenario::load_string(std::string(kBase) + "log: {rate: 50}\nnmpc:\n  rate: 50\n", "s.yaml");
  s.nmpc.constraints.s_z_max.value = 0.5;
  try {
    sim::check(s);
    ADD_FAILURE() << "the NMPC took s_z_max 0.5";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.key, "nmpc");
    EXPECT_EQ(e.line, 6);  // the section's first key
    EXPECT_NE(std::string(e.what()).find("s_z_max"), std::string::npos) << e.what();
  }
  s = scenario::load_string(kBase, "s.yaml", {"nmpc.rate=50"});
  s.inner_loop.gains.kR = 0;
  try {
    sim::check(s);
    ADD_FAILURE() << "the inner loop took kR 0";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.key, "inner_loop");
  }
  // a section given only by --set names it
  s.inner_loop.gains.kR = 2.5;
  s.nmpc.weights.c = 0;
  try {
    sim::check(s);
    ADD_FAILURE() << "the NMPC took a zero jerk weight";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(e.file.find("--set nmpc.rate=50"), std::string::npos) << e.what();
  }
}
