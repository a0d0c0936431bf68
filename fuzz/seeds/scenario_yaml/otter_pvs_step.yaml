# The run of tests/data/reference/fossen/traj_otter_n100_100_nocurrent.csv: the Otter from rest,
# both propellers commanded to 100 rad/s, calm water, 120 s.
#   vessel-sim batch config/scenarios/otter_pvs_step.yaml --out otter.csv
simulation:
  rate_hz: 50        # PVS's h = 0.02 s
  mode: as_fast_as_possible
  duration_s: 120
vessel: otter
commands:
  thruster_speed: {port: 100.0, starboard: 100.0}
