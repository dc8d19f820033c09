// the NMPC's prediction against the MuJoCo truth in closed loop: an observer
// that evaluates, per constraint family, the truth's margin at every physics
// step and the plans' predicted margins of the same instants. margins are in
// the family's unit, relative to the NMPC's bounds (negative: crossed):
// tension and thrust to the nearer end of their range, s_z and sigma below
// their maximum, the distance above its minimum.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "controller/nmpc/constraints.h"
#include "controller/nmpc/layout.h"
#include "controller/nmpc/model.h"
#include "controller/nmpc/uav_reference.h"
#include "sim/adapters.h"
#include "sim/run_observer.h"

namespace cablesim::test {

enum Family { kTension, kThrust, kSz, kSigma, kDistance, kFamilies };
inline const char* family_name(int f) {
  static const char* names[] = {"tension", "thrust", "s_z", "sigma", "distance"};
  return names[f];
}
using Margins = std::array<double, kFamilies>;

inline Margins no_margins() {
  Margins m;
  m.fill(std::numeric_limits<double>::infinity());
  return m;
}

// the worst margin of a family and when (s)
struct Worst {
  double margin = std::numeric_limits<double>::infinity();
  double t = 0;
  void add(double m, double at) {
    if (m < margin) margin = m, t = at;
  }
};

// one plan as the NMPC made it: its measurement time, when it took effect,
// its nodes
struct StoredPlan {
  double t0 = 0, apply_t = 0;
  std::vector<Eigen::VectorXd> x, u;
};

class PredictionProbe : public sim::RunObserver {
 public:
  // per physics step: the time (s), the truth's margins, the margins the plan
  // in effect predicted for that instant (+inf before the first plan)
  std::vector<double> t;
  std::vector<Margins> truth, predicted;
  // every plan, in the order made
  std::vector<StoredPlan> plans;
  // the largest difference (N, stored negated) between the thrust vector
  // the inner loops are given (interpolated between the nodes) and the
  // model's over the control period the plan is flown
  Worst interpolation_force;

  // the truth's worst margin of family f over [from, to] s
  Worst truth_worst(int f, double from = 0, double to = 1e300) const {
    Worst w;
    for (size_t j = 0; j < t.size(); ++j)
      if (t[j] >= from && t[j] <= to) w.add(truth[j][f], t[j]);
    return w;
  }
  // the margins that the plan made closest before `made` (measurement time)
  // predicted for the instant at (s): the model integrated from its node before
  // it; the state rows on the nodes the NMPC leaves free are counted too
  Margins predicted_at(double made, double at) {
    const StoredPlan* best = nullptr;
    for (const auto& p : plans)
      if (p.t0 <= made + 1e-9) best = &p;
    if (!best) return no_margins();
    return plan_margins(*best, at);
  }
  Margins plan_margins(const StoredPlan& p, double at) {
    const double tau = std::clamp(at - p.t0, 0.0, params_.horizon);
    const int k = std::min(static_cast<int>(tau / dt_), params_.nodes - 1);
    Eigen::VectorXd xp(p.x[k].size());
    rk4_->integrate(p.x[k], p.u[k], tau - k * dt_, xp);
    return margins(xp, p.u[k]);
  }
  double dt() const { return dt_; }

  void on_start(const sim::RunContext& c) override {
    loop_ = c.loop;
    params_ = sim::nmpc_params(c.scenario);
    model_ = std::make_unique<nmpc::LoadCableModel>(params_.model);
    con_ = std::make_unique<nmpc::Constraints>(*model_, params_.constraints);
    rk4_ = std::make_unique<nmpc::Rk4>(*model_, 1);
    n_ = params_.model.num_cables();
    dt_ = params_.horizon / params_.nodes;
    rate_ = c.scenario.nmpc.rate;
    g_.resize(con_->rows(false));
  }

  void on_solve(const sim::SolveRecord& r) override {
    const nmpc::Nmpc* m = loop_->nmpc();
    StoredPlan p;
    p.t0 = r.t;
    p.apply_t = r.apply_t;
    for (int k = 0; k <= params_.nodes; ++k) p.x.push_back(m->state(k));
    for (int k = 0; k < params_.nodes; ++k) p.u.push_back(m->input(k));
    // the inner loops' reference between the plan's nodes (interpolated)
    // against the model's motion over the control period it is flown
    const double period = 1.0 / rate_;
    for (int j = 1; j <= 5; ++j) {
      const double tau = period * j / 5;
      Eigen::VectorXd x(p.x[0].size()), xdot(p.x[0].size());
      rk4_->integrate(p.x[0], p.u[0], tau, x);
      model_->dynamics(x, p.u[0], xdot);
      for (int i = 0; i < n_; ++i) {
        const auto kin = nmpc::uav_kinematics(params_.model, x, p.u[0], xdot.segment<3>(nmpc::layout::kV),
                                              xdot.segment<3>(nmpc::layout::kW), i);
        const nmpc::UavReference r = m->uav_reference_at(i, tau);
        const Vec3 f_interp = r.thrust * r.z;
        interpolation_force.add(-(f_interp - kin.f).norm(), p.t0 + tau);
      }
    }
    plans.push_back(std::move(p));
  }

  void on_step(const sim::StepView& v) override {
    const double now = v.d->time;
    while (active_ + 1 < static_cast<long>(plans.size()) && plans[active_ + 1].apply_t <= now + 1e-12) ++active_;
    const bridge::Truth& tr = *v.truth;
    const auto& c = params_.constraints;
    Margins mt = no_margins();
    for (int i = 0; i < n_; ++i) {
      mt[kTension] = std::min(mt[kTension], range_margin(tr.tension[i], c.tension.min, c.tension.max));
      mt[kThrust] = std::min(mt[kThrust], range_margin(tr.thrust[i], c.thrust.min, c.thrust.max));
      mt[kSz] = std::min(mt[kSz], c.cable_z.s_z_max - tr.s_z[i]);
      mt[kSigma] = std::min(mt[kSigma], c.sigma.sigma_max - tr.sigma[i]);
    }
    mt[kDistance] = tr.distance_min - c.distance.min_distance;
    t.push_back(now);
    truth.push_back(mt);
    predicted.push_back(active_ >= 0 ? plan_margins(plans[active_], now) : no_margins());
  }

 private:
  static double range_margin(double v, double lo, double hi) { return std::min(v - lo, hi - v); }

  // per family, the smallest margin of the rows at (x, u)
  Margins margins(const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
    con_->evaluate(x, u, false, g_, nullptr, nullptr);
    const auto& c = params_.constraints;
    Margins m = no_margins();
    int row = 0;
    for (int i = 0; i < n_; ++i) m[kThrust] = std::min(m[kThrust], range_margin(g_[row++], c.thrust.min, c.thrust.max));
    for (int i = 0; i < n_; ++i) m[kSigma] = std::min(m[kSigma], c.sigma.sigma_max - g_[row++]);
    for (int i = 0; i < n_; ++i) m[kSz] = std::min(m[kSz], c.cable_z.s_z_max - g_[row++]);
    for (int i = 0; i < n_ * (n_ - 1); ++i) m[kDistance] = std::min(m[kDistance], g_[row++] - c.distance.min_distance);
    for (int i = 0; i < n_; ++i) m[kTension] = std::min(m[kTension], range_margin(g_[row++], c.tension.min, c.tension.max));
    return m;
  }

  const sim::ClosedLoop* loop_ = nullptr;
  nmpc::NmpcParams params_;
  std::unique_ptr<nmpc::LoadCableModel> model_;
  std::unique_ptr<nmpc::Constraints> con_;
  std::unique_ptr<nmpc::Rk4> rk4_;
  int n_ = 0;
  double dt_ = 0, rate_ = 100;
  long active_ = -1;
  Eigen::VectorXd g_;
};

}  // namespace cablesim::test
