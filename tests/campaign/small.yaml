# 8 short runs using every kind of distribution
name: small
scenario: hover_base.yaml
runs: 8
seed: 11
set:
  duration: 0.2
parameters:
  load.mass: {uniform: [-0.3, 0.3], relative: true}
  uav.mass: {normal: [1.0, 0.1], within: [0.8, 1.2]}
  cable.model: {choice: [rigid, elastic], weights: [3, 1]}
  log.rate: {grid: [50, 100]}
