# falsify the hover stand-in: which load mass and rotor thrust limit make the
# system fall onto the floor 0.2 m below before 0.49 s? once every rotor
# saturates (f < (9.81 + 9.81 m / 4) / 4) the system falls with
# a = g - 16 f / (4 + m) and hits the floor at sqrt(0.4 / a) s with speed
# sqrt(0.4 a), so it falls in time exactly when its top vertical speed
# exceeds 0.4 / 0.49 m/s. the worst case is the corner m = 6 kg, f = 4 N.
name: falsify_hover
scenario: hover_base.yaml
runs: 24
seed: 5
set:
  duration: 0.5
parameters:
  load.mass: {uniform: [0.5, 6.0]}
  uav.rotor_max_thrust: {uniform: [4.0, 8.0]}
falsify:
  budget: 24
  margin: {metric: tracking.max_speed_vertical, at_most: 0.816326531}
  failure_margin: 0
