# the calibration's stand-in as a campaign: 4 runs of 2 s with the load's
# mass varied by up to 10 %
name: calibrate_campaign
scenario: calibrate_standin.yaml
runs: 4
seed: 3
parameters:
  load.mass: {uniform: [-0.1, 0.1], relative: true}
