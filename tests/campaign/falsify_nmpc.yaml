# falsify the paper's NMPC holding a load that is heavier than it believes
# (nmpc_hold_base.yaml: it plans for 4 kg): which truth load mass makes the
# team drop the load onto the floor 2.9 m below within 2 s? within the NMPC's
# thrust limit of 39 N a UAV lifts at most 39 - 9.81 N of load, so the team
# holds at most 4 (39 - 9.81) / 9.81 = 11.9 kg; heavier loads fall, and from
# about 13 kg on they reach the floor before the run ends (a crash, margin
# -1). the light end keeps every limit (4 kg: margin 0.414, the UAV-cable
# distance of the square formation, 1.414 m against 1 m).
name: falsify_nmpc
scenario: nmpc_hold_base.yaml
runs: 10
seed: 3
parameters:
  load.mass: {uniform: [4.0, 14.0]}
falsify:
  budget: 10
  margin: constraints.margin_min
