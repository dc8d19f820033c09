#include "sim/physics.h"

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "models/mjcf.h"

// exported by libmujoco 2.2.2 but missing from its public header
extern "C" MJAPI void mj_implicit(const mjModel* m, mjData* d);

namespace cablesim::sim {

namespace {

std::atomic<int> g_text_warnings{0};

void count_text_warning(const char*) { ++g_text_warnings; }

bool bad(const mjtNum* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (mju_isBad(x[i])) return true;
  }
  return false;
}

}  // namespace

int WarningCounts::total() const {
  int t = text;
  for (int c : by_type) t += c;
  return t;
}

const char* warning_name(int type) {
  static const char* names[mjNWARNING] = {"inertia", "contactfull", "cnstrfull", "vgeomfull",
                                          "badqpos", "badqvel",     "badqacc",   "badctrl"};
  return type >= 0 && type < mjNWARNING ? names[type] : "unknown";
}

Physics::Physics(const scenario::Scenario& s) : xml_(models::build_mjcf(s)) {
  mju_user_warning = count_text_warning;
  m_ = models::compile_mjcf(xml_);
  d_ = mj_makeData(m_);
  if (!d_) {
    mj_deleteModel(m_);
    throw std::runtime_error("MuJoCo could not allocate mjData");
  }
  ix_ = models::ModelIndex::resolve(m_, static_cast<int>(s.uavs.size()));
  // the fluid medium of MuJoCo's inertia-box drag model, and its constant wind
  const auto& aero = s.disturbances.aerodynamics;
  m_->opt.density = aero.density;
  m_->opt.viscosity = aero.viscosity;
  set_wind(aero.wind[0], aero.wind[1], aero.wind[2]);
  g_text_warnings = 0;
}

void Physics::set_wind(double wx, double wy, double wz) {
  m_->opt.wind[0] = wx;
  m_->opt.wind[1] = wy;
  m_->opt.wind[2] = wz;
}

Physics::~Physics() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

StepStatus Physics::check_acc() {
  return bad(d_->qacc, m_->nv) ? StepStatus::diverged : StepStatus::ok;
}

StepStatus Physics::forward() {
  if (bad(d_->qpos, m_->nq) || bad(d_->qvel, m_->nv) || bad(d_->ctrl, m_->nu)) return StepStatus::diverged;
  mj_forward(m_, d_);
  return check_acc();
}

StepStatus Physics::refresh_acceleration() {
  if (bad(d_->ctrl, m_->nu)) return StepStatus::diverged;
  mj_forwardSkip(m_, d_, mjSTAGE_VEL, 0);
  return check_acc();
}

StepStatus Physics::integrate() {
  // the integrators of mj_step, without its checks that reset the data
  switch (m_->opt.integrator) {
    case mjINT_EULER: mj_Euler(m_, d_); break;
    case mjINT_RK4: mj_RungeKutta(m_, d_, 4); break;
    default: mj_implicit(m_, d_); break;
  }
  if (bad(d_->qpos, m_->nq) || bad(d_->qvel, m_->nv)) return StepStatus::diverged;
  return StepStatus::ok;
}

WarningCounts Physics::warnings() const {
  WarningCounts w;
  for (int i = 0; i < mjNWARNING; ++i) w.by_type[i] = d_->warning[i].number;
  w.text = g_text_warnings;
  return w;
}

}  // namespace cablesim::sim
