# The Otter autopilot (examples/otter_autopilot/node.py) in lockstep with the node over
# 10 seeds x 3 sea states, each pair on a ROS domain of its own (docs/sweeps.md). From the
# repository's folder, with rclpy in python3 (see "Controllers in the loop"):
#   target/release/vessel-sim sweep examples/sweeps/otter_autopilot_closed_loop.yaml --jobs 2
scenario: ../scenarios/otter_autopilot.yaml
duration_s: 60
seeds: 10
axes:
  environment.waves.hs_m: [0.5, 1.25, 2.0]
metrics:
  rms_heading_error_deg: {rms: "deg(wrap(psi - rad(60)))", from_s: 30}
  max_heading_error_deg: {max_abs: "deg(wrap(psi - rad(60)))", from_s: 30}
  mean_surge_mps: {mean: u, from_s: 30}
  max_abs_roll_deg: {max_abs: "deg(phi)"}
closed_loop:
  controller: python3 examples/otter_autopilot/node.py --ros-args -r __ns:=/otter -p heading_deg:=60.0 -p speed_mps:=1.5 -p use_sim_time:=true
  timeout_s: 120           # wall clock per run
  domain_ids: 1..=20       # one per parallel run
