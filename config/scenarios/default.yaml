# The default scenario (embedded in the binary): the Otter USV at rest in a moderate sea,
# with wind and current, waiting for a controller's commands on the node's topics.
#
# Vessel: `otter_consistent`, Fossen's PVS Otter with its payload inside the hydrostatic
# balance (see config/vessels/otter_consistent.yaml: PVS's `otter` counts the payload's
# weight twice and creeps ahead at 0.12 m/s with its propellers stopped).
simulation:
  rate_hz: 100          # physics and loop rate, Hz
  mode: realtime        # realtime | faster_than_realtime | as_fast_as_possible | paused | lockstep
  real_time_factor: 1.0
  seed: 1               # one seed reproduces every random source (waves, gusts, current)

vessel: otter_consistent

# Where the NED origin lies (Trondheimsfjorden) and the earth's field there (WMM, about
# 2026: 51.6 uT, inclination 74.6 deg down, declination 3.9 deg east) for the sensors.
origin: {lat_deg: 63.4400, lon_deg: 10.4000, height_m: 0.0}
magnetic_field: {intensity_nt: 51600.0, declination_deg: 3.9, inclination_deg: 74.6}
sensors:                        # the Otter's IMU, GNSS and compass; the IMU at 50 Hz here
  - {name: imu, rate_hz: 50}

initial:
  at_equilibrium: true          # draft and trim where the restoring model balances
  eta: {north_m: 0.0, east_m: 0.0, down_m: 0.0, roll_deg: 0.0, pitch_deg: 0.0, yaw_deg: 0.0}
  nu: {u_mps: 0.0, v_mps: 0.0, w_mps: 0.0, p_deg_s: 0.0, q_deg_s: 0.0, r_deg_s: 0.0}

environment:
  ramp_s: 10.0                  # the wind, sea and current build up over the first 10 s
  wind:
    speed_mps: 6.0              # moderate breeze at 10 m
    direction_from_deg: 45.0    # from the north-east
    gusts: {spectrum: norsok}
  waves:
    spectrum: jonswap
    hs_m: 1.25                  # lower bound of a moderate sea (Douglas 3, WMO sea state 4)
    tp_s: 5.5
    gamma: 3.3
    direction_from_deg: 30.0
    n_frequencies: 100
    spreading: {s: 2.0, n_directions: 5}
  current:
    speed_mps: 0.3
    direction_to_deg: 90.0      # flowing east
    gauss_markov:
      speed: {mu_per_s: 0.001, sigma_mps_per_sqrt_s: 0.002, min_mps: 0.0, max_mps: 0.6}
