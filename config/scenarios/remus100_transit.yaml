# REMUS 100 at 10 m depth, propeller at full speed (1525 rpm = 159.7 rad/s): it settles
# at about 2.5 m/s. The vessel file has no fins: steer with the direct tau, here a yaw
# moment for 20 s (a turn) and a pitch moment (a dive) later.
simulation:
  rate_hz: 100
  mode: realtime
  duration_s: 120
vessel: remus100
initial:
  eta: {down_m: 10.0}
commands:
  thruster_speed: {propeller: 159.7}
timeline:
  - at_s: 30.0
    wrench: {tau: {n_nm: 1.0}, duration_s: 20.0}
  - at_s: 70.0
    wrench: {tau: {m_nm: -2.0}, duration_s: 10.0}
