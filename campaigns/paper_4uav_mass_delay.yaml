# the paper's 4-UAV scenario with the load mass within +-30 % and a fixed
# NMPC delay of 0 to 50 ms (cablesim campaign / cablesim falsify; see
# docs/campaign.md). wind joins as a parameter once the disturbance keys exist.
name: paper_4uav_mass_delay
scenario: ../scenarios/paper_4uav.yaml
runs: 200
seed: 1
set:
  duration: 10
parameters:
  load.mass: {uniform: [-0.3, 0.3], relative: true}
  nmpc.delay: {uniform: [0, 0.05]}
falsify:
  budget: 60
  margin: constraints.margin_min
