# The REMUS 100 AUV with the depth-and-heading autopilot (examples/remus_autopilot): from
# 10 m depth heading North to the autopilot's setpoints, steering with its rudder and stern
# planes (fins/cmd) in a 0.2 m/s current; the propeller holds 1525 rpm (scenario command).
# Lockstep: the simulator publishes tick k and integrates tick k+1 only when a command
# stamped >= tick k arrives (fins/cmd with `stamp=<sec>.<nanosec>` in layout.dim[0].label).
simulation:
  rate_hz: 100
  mode: lockstep
  real_time_factor: 1.0       # for mode faster_than_realtime
  seed: 3
  duration_s: 120
  lockstep_timeout_s: 2.0
ros:
  namespace: /remus
  publish_rate_hz: 20        # the controller's rate: it answers every published tick
vessel: remus100
initial:
  at_equilibrium: true       # roll and pitch where weight and buoyancy balance
  eta: {down_m: 10.0}
  nu: {u_mps: 2.4}
  thruster_speed: {propeller: 159.69762655748116}   # already turning at the commanded speed
commands:
  thruster_speed: {propeller: 159.69762655748116}   # rad/s = 1525 rpm: about 2.5 m/s
environment:
  ramp_s: 10.0               # the current builds up over the first 10 s
  current:
    speed_mps: 0.2
    direction_to_deg: 200.0
