// the simulated world: an mjModel (immutable but for the wind, see set_wind)
// and its mutable mjData, stepped without MuJoCo's automatic reset. every
// MuJoCo warning is counted.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <string>

#include "models/index.h"
#include "scenarios/scenario.h"

namespace cablesim::sim {

enum class StepStatus { ok, diverged };

// MuJoCo warning counts by type (mjtWarning), plus text warnings of mju_warning
struct WarningCounts {
  std::array<int, mjNWARNING> by_type{};
  int text = 0;
  int total() const;
};

class Physics {
 public:
  // generates and compiles the scenario's model; throws on failure (configuration time)
  explicit Physics(const scenario::Scenario& s);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  const mjModel* model() const { return m_; }
  mjData* data() { return d_; }
  const mjData* data() const { return d_; }
  const models::ModelIndex& index() const { return ix_; }
  const std::string& xml() const { return xml_; }

  // positions, velocities, forces and accelerations at the current time
  StepStatus forward();
  // recompute only forces and accelerations after ctrl changed (positions and
  // velocities unchanged)
  StepStatus refresh_acceleration();
  // advance one timestep from the last forward()/refresh_acceleration()
  StepStatus integrate();

  // the one run-time change of the environment: the wind (m/s, world) that
  // MuJoCo's fluid forces see from the next forward() on. the medium's density
  // and viscosity (scenario disturbances.aerodynamics) are set at construction.
  void set_wind(double wx, double wy, double wz);

  WarningCounts warnings() const;
  double time() const { return d_->time; }

 private:
  StepStatus check_acc();
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  models::ModelIndex ix_;
  std::string xml_;
};

// names of MuJoCo's warning types, for reports
const char* warning_name(int type);

}  // namespace cablesim::sim
