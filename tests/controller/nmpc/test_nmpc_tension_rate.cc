// constraints.tension_rate: the tension of a plan's first node stays within
// max d of the plan in effect (d: the time since that plan's measurement),
// from the static tensions at the first step, on the paper's manoeuvre from
// rest, whose unbounded first plan steps every tension by several newtons.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "controller/nmpc/model.h"
#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/paper_problem.h"

using namespace cablesim;
using namespace cablesim::nmpc;
using namespace cablesim::nmpc::layout;
using Eigen::VectorXd;

namespace {

constexpr double kPeriod = 0.01;  // s, control period

// the largest step of a node-0 tension from one plan to the next over a
// closed loop of `steps` control periods on the nominal model (the plant
// moved by RK4 with the first input); the first plan's from the static
// tensions of the rest state (the load's weight shared by 4 vertical cables)
double largest_tension_step(const NmpcParams& p, int steps) {
  Nmpc nmpc(p);
  const Reference ref = paper_reference(p, 9.8);
  const LoadCableModel model(p.model);
  Rk4 plant(model, 4);
  VectorXd x = rest_state(4), xn(x.size());
  VectorXd before = VectorXd::Constant(4, p.model.load_mass * 9.81 / 4.0);
  double largest = 0.0;
  for (int step = 0; step < steps; ++step) {
    if (step > 0) nmpc.shift(kPeriod);
    // the plan in effect now: the previous one, shifted
    if (step > 0)
      for (int i = 0; i < 4; ++i) before[i] = nmpc.input(0)[t(i)];
    nmpc.prepare(ref);
    const SolveStats st = nmpc.feedback(x);
    EXPECT_EQ(st.status, SolveStatus::success) << "step " << step;
    for (int i = 0; i < 4; ++i) largest = std::max(largest, std::abs(nmpc.input(0)[t(i)] - before[i]));
    plant.integrate(x, nmpc.input(0), kPeriod, xn);
    x = xn;
  }
  return largest;
}

}  // namespace

TEST(NmpcTensionRate, BoundsTheFirstTensionOfEveryPlan) {
  NmpcParams p = paper_params();
  const double free = largest_tension_step(p, 30);
  // the manoeuvre asks for a step the bound below removes
  EXPECT_GT(free, 3.0);
  p.constraints.tension_rate.enabled = true;
  p.constraints.tension_rate.max = 100.0;  // N/s: 1 N per period
  p.constraints.tension_rate.period = kPeriod;
  const double bounded = largest_tension_step(p, 30);
  // a soft bound with the tension rows' penalty: kept to the solver's tolerance
  EXPECT_LT(bounded, 1.0 + 1e-3);
  EXPECT_GT(bounded, 0.5);  // and active: the plans move as fast as it allows
}

TEST(NmpcTensionRate, ValidationNamesTheField) {
  NmpcParams p = paper_params();
  p.constraints.tension_rate.enabled = true;
  p.constraints.tension_rate.max = 0.0;
  try {
    Nmpc bad(p);
    FAIL() << "a zero rate was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("constraints.tension_rate.max"), std::string::npos) << e.what();
  }
  p.constraints.tension_rate.max = 100.0;
  p.constraints.tension.enabled = false;
  EXPECT_THROW(Nmpc{p}, std::invalid_argument);
}
