# Fossen's offshore supply vessel (MSS supply.mat) under way on its main propellers,
# then the bow and stern tunnel thrusters push it sideways, and a main propeller fails.
simulation:
  rate_hz: 20
  mode: realtime
  duration_s: 300
ros:
  publish_rate_hz: 10    # must divide simulation.rate_hz
vessel: supply
initial: {at_equilibrium: true}
commands:
  thruster_speed: {main_port: 8.0, main_starboard: 8.0}    # rad/s
timeline:
  - at_s: 100.0
    thruster_speed: {main_port: 0.0, main_starboard: 0.0, bow_tunnel_1: 20.0, bow_tunnel_2: 20.0, stern_tunnel_1: 20.0, stern_tunnel_2: 20.0}
  - at_s: 200.0
    thruster_speed: {main_port: 10.0, main_starboard: 10.0, bow_tunnel_1: 0.0, bow_tunnel_2: 0.0, stern_tunnel_1: 0.0, stern_tunnel_2: 0.0}
    fail_thrusters: [main_starboard]
