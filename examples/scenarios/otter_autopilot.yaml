# The Otter USV with the heading-and-speed autopilot (examples/otter_autopilot) in a
# moderate sea with current: the closed-loop test's scenario and the tutorial's.
# Lockstep: the simulator publishes tick k and integrates tick k+1 only when a command
# stamped >= tick k arrives (thrusters/cmd with `stamp=<sec>.<nanosec>` in
# layout.dim[0].label, or cmd_wrench_stamped): deterministic, as fast as the controller.
simulation:
  rate_hz: 100
  mode: lockstep
  real_time_factor: 1.0       # for mode faster_than_realtime
  seed: 7
  duration_s: 150
  lockstep_timeout_s: 2.0    # then it goes on (counted); tick 0 is re-offered until the first answer
ros:
  namespace: /otter
  publish_rate_hz: 20        # the controller's rate: it answers every published tick
vessel: otter_consistent            # starts at rest at the origin, heading North
initial: {at_equilibrium: true}     # draft and trim where the restoring model balances
# Where NED (0, 0, 0) lies and the earth's field there (Trondheimsfjorden, WMM): the compass
# reads magnetic North, so a controller on the sensors needs the declination (3.9 deg East).
origin: {lat_deg: 63.44, lon_deg: 10.40, height_m: 0.0}
magnetic_field: {intensity_nt: 51600.0, declination_deg: 3.9, inclination_deg: 74.6}
environment:
  ramp_s: 10.0               # the sea, wind and current build up over the first 10 s
  waves:
    spectrum: jonswap
    hs_m: 1.25               # "moderate" (WMO sea state 4 starts at 1.25 m)
    tp_s: 6.5
    gamma: 3.3
    direction_from_deg: 30.0
    n_frequencies: 100
  wind:
    speed_mps: 8.0
    direction_from_deg: 40.0
  current:
    speed_mps: 0.4
    direction_to_deg: 135.0
