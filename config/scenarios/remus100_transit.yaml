# REMUS 100 at 10 m depth, propeller at full speed (1525 rpm = 159.7 rad/s): it settles
# at about 2.5 m/s. It steers with its fins: the rudder at +10 deg for 20 s (a turn to
# starboard), later the stern planes at +5 deg for 10 s (bow down: a dive).
simulation:
  rate_hz: 100
  mode: realtime
  duration_s: 120
vessel: remus100
initial:
  at_equilibrium: true
  eta: {down_m: 10.0}
commands:
  thruster_speed: {propeller: 159.69762655748116}
timeline:
  - at_s: 30.0
    fin_angle_deg: {rudder: 10}
  - at_s: 50.0
    fin_angle_deg: {rudder: 0}
  - at_s: 70.0
    fin_angle_deg: {stern_planes: 5}
  - at_s: 80.0
    fin_angle_deg: {stern_planes: 0}
