# Two Otters in a crossing encounter, each steered by its own heading-and-speed autopilot
# (examples/otter_autopilot/node.py, started once per vessel in the vessel's namespace):
#   target/release/vessel-sim run examples/scenarios/otter_crossing.yaml
#   python3 examples/otter_autopilot/node.py --ros-args -r __ns:=/alpha -r __node:=alpha_autopilot \
#       -p heading_deg:=130.0 -p speed_mps:=1.5 -p use_sim_time:=true
#   python3 examples/otter_autopilot/node.py --ros-args -r __ns:=/bravo -r __node:=bravo_autopilot \
#       -p heading_deg:=0.0 -p speed_mps:=1.5 -p use_sim_time:=true
# alpha comes from the west heading east, bravo from the south heading north: bravo is on
# alpha's starboard side, so alpha is the give-way vessel (COLREGs rule 15) and alters to
# starboard, to 130 deg, passing astern of bravo, which stands on at 0 deg. On their first
# courses they would meet at the origin after 40 s.
# Lockstep: tick k+1 is integrated once both autopilots have answered tick k.
simulation:
  rate_hz: 100
  mode: lockstep
  seed: 7
  duration_s: 90
  lockstep_timeout_s: 2.0
ros:
  publish_rate_hz: 20        # the controllers' rate: they answer every published tick
  markers_rate_hz: 0
environment:
  ramp_s: 10.0               # the sea, wind and current build up over the first 10 s
  waves:
    spectrum: jonswap
    hs_m: 1.0
    tp_s: 6.0
    direction_from_deg: 30.0
    n_frequencies: 50
  wind:
    speed_mps: 6.0
    direction_from_deg: 40.0
  current:
    speed_mps: 0.2
    direction_to_deg: 135.0
vessels:
  - name: alpha              # give-way: from the west, heading east
    vessel: otter_consistent
    lockstep: true
    initial:
      at_equilibrium: true   # draft and trim where the restoring model balances
      eta: {north_m: 0.0, east_m: -60.0, yaw_deg: 90.0}
  - name: bravo              # stand-on: from the south, heading north
    vessel: otter_consistent
    lockstep: true
    initial:
      at_equilibrium: true
      eta: {north_m: -60.0, east_m: 0.0, yaw_deg: 0.0}
