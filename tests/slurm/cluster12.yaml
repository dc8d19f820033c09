# 12 runs of 2 s of the paper's NMPC holding a load of varied mass and delay:
# the campaign of the local Slurm test, 3 runs per array task of 4
name: cluster12
scenario: ../campaign/nmpc_hold_base.yaml
runs: 12
seed: 9
parameters:
  load.mass: {uniform: [4.0, 14.0]}
  nmpc.delay: {uniform: [0, 0.02]}
