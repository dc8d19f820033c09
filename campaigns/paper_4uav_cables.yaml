# the paper's 4-UAV scenario with rigid and elastic cables (grid: runs
# alternate between them), an off-centre CoM chosen from three, and the UAV
# mass spread normally
name: paper_4uav_cables
scenario: ../scenarios/paper_4uav.yaml
runs: 100
seed: 2
set:
  duration: 10
parameters:
  cable.model: {grid: [rigid, elastic]}
  load.com_offset: {choice: [[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]]}
  uav.mass: {normal: [1.0, 0.05], within: [0.85, 1.15]}
