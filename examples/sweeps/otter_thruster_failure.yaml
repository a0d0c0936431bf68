# The Otter under way (both propellers at 100 rad/s) in the default scenario's sea, wind and
# current, its starboard propeller failing at a random time: 20 seeds x 3 sea states x 4 wave
# directions, 240 runs (docs/sweeps.md):
#   target/release/vessel-sim sweep examples/sweeps/otter_thruster_failure.yaml --out failure-runs
scenario: default
seed: 1                    # the sweep's seed: every run's random draws
duration_s: 60
every: 10                  # write every 10th step (the metrics see every step)
seeds: 20                  # simulation.seed 1..=20
set:                       # the same change in every run
  commands.thruster_speed: {port: 100, starboard: 100}
  timeline[0]: {at_s: 30, fail_thrusters: [starboard]}
axes:                      # the product, in this order (the seeds last, fastest)
  environment.waves.hs_m: [0.5, 1.25, 2.0]
  environment.waves.direction_from_deg: 0..360 step 90      # 0, 90, 180, 270
random:                    # drawn per run, uniform in [low, high)
  timeline[0].at_s: {uniform: [10, 50]}
metrics:                   # summary columns: AGGREGATE[_abs]: a column or an expression
  max_distance_m: {max: "sqrt(N^2 + E^2)"}
  final_heading_deg: {final: "deg(wrap(psi))"}
  max_yaw_rate_deg_s: {max_abs: "deg(r)"}
  max_abs_roll_deg: {max_abs: "deg(phi)"}
  rms_surge_mps: {rms: u, from_s: 10}
  energy_j: {integral_abs: "port_thrust*u + starboard_thrust*u"}
  settle_s: {settle: u, target: 1.9, band: 0.1}
