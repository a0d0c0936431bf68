# A fleet in one sea: two Otters on crossing courses (a COLREGs crossing situation: bravo
# has alpha on her starboard side and is the give-way vessel) and a REMUS 100 transiting
# below them, in the default scenario's sea, wind and current.
#
# On these courses at equal speed the two Otters would meet at the origin after about a
# minute (in calm water they do: an overlap of their hulls is counted, contact is not
# modelled). Open loop, the sea and the wind turn them off their courses within seconds,
# so each needs a controller on its topics (namespaces /alpha and /bravo): a heading
# autopilot to hold the collision course, a collision-avoidance controller to leave it.
# In lockstep (`simulation.mode: lockstep`) the node waits for the vessels marked
# `lockstep: true`.
#   vessel-sim batch config/scenarios/fleet_crossing.yaml --duration 90 --out crossing.csv
# writes crossing.alpha.csv, crossing.bravo.csv, crossing.remus.csv and
# crossing.encounters.csv.
simulation:
  rate_hz: 100
  mode: realtime
  seed: 1
  duration_s: 120

environment:
  ramp_s: 10.0
  wind:
    speed_mps: 6.0
    direction_from_deg: 45.0
    gusts: {spectrum: norsok}
  waves:
    spectrum: jonswap
    hs_m: 1.25
    tp_s: 5.5
    gamma: 3.3
    direction_from_deg: 30.0
    n_frequencies: 100
    spreading: {s: 2.0, n_directions: 5}
  current:
    speed_mps: 0.3
    direction_to_deg: 90.0
    gauss_markov:
      speed: {mu_per_s: 0.001, sigma_mps_per_sqrt_s: 0.002, min_mps: 0.0, max_mps: 0.6}

vessels:
  - name: alpha                 # stand-on: from the west, heading east
    vessel: otter_consistent
    lockstep: true
    initial:
      at_equilibrium: true      # draft and trim where the restoring model balances
      eta: {north_m: 0.0, east_m: -150.0, yaw_deg: 90.0}
    commands:
      thruster_speed: {port: 90, starboard: 90}
  - name: bravo                 # give-way: from the south, heading north
    vessel: otter_consistent
    lockstep: true
    initial:
      at_equilibrium: true
      eta: {north_m: -150.0, east_m: 0.0, yaw_deg: 0.0}
    commands:
      thruster_speed: {port: 90, starboard: 90}
  - name: remus                 # an AUV at 10 m, crossing under both tracks
    vessel: remus100
    namespace: /auv/remus
    initial:
      at_equilibrium: true
      eta: {north_m: -100.0, east_m: -100.0, down_m: 10.0, yaw_deg: 45.0}
    commands:
      thruster_speed: {propeller: 159.69762655748116}

timeline:
  - at_s: 60                    # the AUV turns to port
    vessel: remus
    fin_angle_deg: {rudder: -10}
  - at_s: 75
    vessel: remus
    fin_angle_deg: {rudder: 0}
  - at_s: 90                    # the wind freshens for everyone
    wind: {speed_mps: 10.0, direction_from_deg: 60.0, gusts: {spectrum: norsok}}
