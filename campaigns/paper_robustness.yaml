# robustness of the paper's 4-UAV manoeuvre (first 10 s: the transfer and the
# settling) to what the NMPC does not model: the load's true mass +-30 %, an
# NMPC inertia off by a factor 0.7 to 1.3, elastic cables of 5 to 50 kN/m,
# wind of 0 to 6 m/s along x in air, and a fixed NMPC delay of 0 to 50 ms.
name: paper_robustness
scenario: ../scenarios/paper_4uav.yaml
runs: 200
seed: 7
set:
  duration: 10
  cable.model: elastic
  cable.damping: 50
  disturbances.aerodynamics.density: 1.2
  disturbances.aerodynamics.wind: [0, 0, 0]
parameters:
  load.mass: {uniform: [-0.3, 0.3], relative: true}
  nmpc.model.load_inertia_scale: {uniform: [0.7, 1.3]}
  cable.stiffness: {uniform: [5000, 50000]}
  disturbances.aerodynamics.wind[0]: {uniform: [0, 6]}
  nmpc.delay: {uniform: [0, 0.05]}
falsify:
  budget: 60
  margin: constraints.margin_min
