# Fossen's offshore supply vessel on dynamic positioning (examples/supply_dp): Hs 2.5 m,
# 10 m/s wind (NORSOK gusts) and 0.5 m/s current, all from off the bow. The closed-loop
# test's scenario.
# Lockstep: the DP answers each published tick on cmd_wrench_stamped (the tick's stamp).
simulation:
  rate_hz: 20
  mode: lockstep
  real_time_factor: 1.0       # for mode faster_than_realtime
  seed: 11
  duration_s: 900
  lockstep_timeout_s: 2.0    # then it goes on (counted); tick 0 is re-offered until the first answer
ros:
  namespace: /supply
  publish_rate_hz: 5
vessel: supply               # starts at rest on the setpoint (the origin), heading North
initial: {at_equilibrium: true}   # draft and trim where the restoring model balances
environment:
  ramp_s: 10.0               # the sea, wind and current build up over the first 10 s
  waves:
    spectrum: jonswap
    hs_m: 2.5
    tp_s: 7.0                # DNV-RP-C205: Tp / sqrt(Hs) = 4.4, inside JONSWAP's 3.6..5
    gamma: 2.0               # DNV-RP-C205: gamma = exp(5.75 - 1.15 Tp / sqrt(Hs)) = 1.9
    direction_from_deg: 15.0
    n_frequencies: 100
  wind:
    speed_mps: 10.0          # mean at 10 m
    direction_from_deg: 30.0
    gusts: {spectrum: norsok} # NORSOK gust spectrum: what the wind feed-forward is for
  current:
    speed_mps: 0.5
    direction_to_deg: 200.0
