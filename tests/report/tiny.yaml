# 4 runs of 1 s of the paper's NMPC holding a load of varied mass: a report with
# margins on both sides of zero, solve times and a choice parameter
name: report_tiny
scenario: ../campaign/nmpc_hold_base.yaml
runs: 4
seed: 5
set:
  duration: 1
parameters:
  load.mass: {uniform: [4.0, 40.0]}
  nmpc.delay: {choice: [0, 0.01]}
