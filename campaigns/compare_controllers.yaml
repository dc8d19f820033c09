# the NMPC against the cooperative geometric controller on the paper's
# manoeuvre (first 10 s), both through the same sampled disturbances: the
# grid over controller with paired draws gives runs 2k and 2k + 1 the same
# load mass (+-30 %), nominal inertia (x 0.7 to 1.3), elastic cables (5 to
# 50 kN/m), wind (0 to 6 m/s along x) and computation delay (0 to 50 ms), and
# the same scenario seed. campaign.json "by.controller" holds each one's
# violation rates (Wilson intervals) and step costs.
name: compare_controllers
scenario: ../scenarios/compare/paper_4uav_nmpc.yaml
runs: 200
seed: 7
paired: true
set:
  duration: 10
  cable.model: elastic
  cable.damping: 50
  disturbances.aerodynamics.density: 1.2
  disturbances.aerodynamics.wind: [0, 0, 0]
parameters:
  controller: {grid: [nmpc, {type: geometric, rate: 100, tension_floor: 7}]}
  load.mass: {uniform: [-0.3, 0.3], relative: true}
  nmpc.model.load_inertia_scale: {uniform: [0.7, 1.3]}
  cable.stiffness: {uniform: [5000, 50000]}
  disturbances.aerodynamics.wind[0]: {uniform: [0, 6]}
  nmpc.delay: {uniform: [0, 0.05]}
