# Calm water, Fossen's Otter USV (PVS parameters) under way, both propellers at
# 100 rad/s, a turn to port at 20 s and back at 60 s.
# No wind, waves or current: the turn is the thrusters' alone (tests/batch_cli.rs).
# PVS's Otter is course-unstable at this speed (its Munk moment in yaw): it stays in a
# 15 deg/s turn after 60 s; `vessel: otter_consistent` comes back to a straight course.
simulation:
  rate_hz: 100
  substeps: 1
  integrator: rk4
  mode: realtime
  real_time_factor: 1.0
  seed: 1

vessel: otter

initial:
  at_equilibrium: true   # PVS's payload load: ~4 cm deeper and trimmed by the bow, found from g(eta)
  eta: {north_m: 0.0, east_m: 0.0, down_m: 0.0, roll_deg: 0.0, pitch_deg: 0.0, yaw_deg: 0.0}
  nu: {u_mps: 0.0, v_mps: 0.0, w_mps: 0.0, p_deg_s: 0.0, q_deg_s: 0.0, r_deg_s: 0.0}

commands:
  thruster_speed: {port: 100.0, starboard: 100.0}   # rad/s

timeline:
  - at_s: 20.0
    thruster_speed: {port: 60.0, starboard: 100.0}  # turn to port
  - at_s: 60.0
    thruster_speed: {port: 100.0, starboard: 100.0}
