simulation:
  rate_hz: 20
  seed: 2
environment:
  current: {speed_mps: 0.2, direction_to_deg: 45}
vessels:
  - name: alpha
    vessel: otter_consistent
    initial:
      eta: {north_m: 10, yaw_deg: 30}
  - name: bravo
    vessel: supply
    namespace: /ships/bravo
    commands:
      tau: {x_n: 1000}
  - name: charlie
    vessel: remus100
    initial:
      eta: {down_m: 5}
timeline:
  - at_s: 3
    vessel: alpha
    thruster_speed: {starboard: 20}
  - at_s: 4
    wrench: {tau: {y_n: 20}, duration_s: 1}
    vessel: bravo
