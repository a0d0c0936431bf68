# The default scenario: Fossen's Otter USV, 100 Hz real time, state published at 50 Hz.
simulation:
  rate_hz: 100
  mode: realtime
  seed: 1
ros:
  node_name: vessel_sim
  namespace: /otter
  frames: enu_flu
  publish_rate_hz: 50
vessel: otter
initial:
  eta: [0, 0, 0, 0, 0, 0]
  nu: [0, 0, 0, 0, 0, 0]
