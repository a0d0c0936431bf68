# Offshore supply vessel of Fossen's MSS toolbox (ShipX/Veres data, HYDRO/vessels_shipx/
# supply/supply.mat; tests/data/reference/fossen/supply_main_mss.json and
# tests/data/reference/raos/mss_supply_veres/). Lpp = 82.8 m, B = 19.2 m, T = 6 m, m = 6362 t.
# CO at Lpp/2 on the waterline; SI units.
# From the data: mass, M_RB (hence CG and inertia about CO), M_A = A(w = 3.14 rad/s) as
# the high-frequency added mass, GM_T, GM_L, displacement.
# ESTIMATES (not in the data, marked below): damping, waterplane area, LCF, thrusters.
name: supply
description: >
  MSS offshore supply vessel, 6-DOF, with the six-thruster layout of PVS's supply model.
sources:
  - "MSS HYDRO/vessels_shipx/supply/supply.mat (vessel.main, vessel.MRB, vessel.A)"
  - "T. I. Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Wiley 2021"
  - "PythonVehicleSimulator vehicles/supply.py (thruster layout and B matrix)"
attitude: euler
water_density_kg_m3: 1025
gravity_mps2: 9.8100004

rigid_body:
  # vessel.MRB: CG = [-5.3859, 0, -1.3] m from CO (LCG -5.386 m, VCG 7.3 m above the keel).
  mass_kg: 6362208.5
  cg_m: [-5.385919599994247, 0.0, -1.2999999135520315]
  inertia_about: co
  inertia_kg_m2:
    - [298059260.0, 0.0, -44546243.535]
    - [0.0, 2921450770.86, 0.0]
    - [-44546243.535, 0.0, 2910698770.86]

added_mass:
  # vessel.A(:,:,end), the added mass at the highest frequency computed (pi rad/s).
  matrix:
    - [455493.849914, 0, 0, 0, 0, 0]
    - [0, 1516201.6, 0, 3067235.2, 0, -10761648.415]
    - [0, 0, 11333216, 0, 107304982.185, 0]
    - [0, 3067235.2, 0, 64513228, 0, -80287774.1815]
    - [0, 0, 107304982.185, 0, 4804457011.12, 0]
    - [0, -10761648.415, 0, -80287774.1815, 0, 915782303.229]

damping:
  # ESTIMATE. Surge, sway, yaw: M_ii / T with T = 100 s, 100 s, 50 s; heave, roll, pitch:
  # 2 zeta w_n M_ii with zeta = 0.2, 0.05, 0.2 and w_n = sqrt(G_ii / M_ii).
  # M11 = 6.8177e6, M22 = 7.8784e6, M66 = 3.8265e9; M33 = 1.7695e7, M44 = 3.6257e8,
  # M55 = 7.7259e9; G33 = 1.2266e7, G44 = 1.3381e8, G55 = 6.8236e9 (about CO).
  linear_diagonal: [68177.0, 78784.0, 5.8930e6, 2.2027e7, 2.9043e9, 7.6530e7]
  # ESTIMATE: surge resistance 1/2 rho S C_T |u| u with S = 1820 m^2, C_T = 0.003.
  quadratic_diagonal: [2798.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  cross_flow:
    length_m: 82.8
    draft_m: 6.0
    beam_m: 19.2
    strips: 20
    rule: midpoint

restoring:
  # GM_T = 2.144 m, GM_L = 103.628 m, V = 6207.03 m^3 (supply.mat). ESTIMATE: A_wp from
  # C_wp = (1 + 2 C_B) / 3 = 0.7673 (C_B = 0.651): A_wp = 0.7673 Lpp B = 1219.9 m^2, and
  # the centre of flotation taken at the LCB (-5.386 m).
  surface:
    waterplane_area_m2: 1219.9
    displacement_m3: 6207.032683
    gm_t_m: 2.144
    gm_l_m: 103.628
    lcf_m: -5.386

thrusters:
  # ESTIMATE: PVS supply.py's layout (for its L = 76.2 m model) kept as is: four tunnel
  # thrusters (sway) at x = 30, 22, -22, -30 m with K = 3.2 N/rpm^2 up to 250 rpm, two main
  # propellers at y = -+8 m with K = 31.2 N/rpm^2 up to 160 rpm; K converted to
  # N/(rad/s)^2 (x (30/pi)^2), speeds to rad/s. Shaft time constant 1 s.
  - {name: bow_tunnel_1, position_m: [30.0, 0.0, 3.0], direction: [0, 1, 0], thrust: {k_ahead: 291.8050088899328, k_astern: 291.8050088899328}, time_constant_s: 1.0, speed_min: -26.17993877991494, speed_max: 26.17993877991494}
  - {name: bow_tunnel_2, position_m: [22.0, 0.0, 3.0], direction: [0, 1, 0], thrust: {k_ahead: 291.8050088899328, k_astern: 291.8050088899328}, time_constant_s: 1.0, speed_min: -26.17993877991494, speed_max: 26.17993877991494}
  - {name: stern_tunnel_1, position_m: [-22.0, 0.0, 3.0], direction: [0, 1, 0], thrust: {k_ahead: 291.8050088899328, k_astern: 291.8050088899328}, time_constant_s: 1.0, speed_min: -26.17993877991494, speed_max: 26.17993877991494}
  - {name: stern_tunnel_2, position_m: [-30.0, 0.0, 3.0], direction: [0, 1, 0], thrust: {k_ahead: 291.8050088899328, k_astern: 291.8050088899328}, time_constant_s: 1.0, speed_min: -26.17993877991494, speed_max: 26.17993877991494}
  - {name: main_port, position_m: [-38.0, -8.0, 4.0], direction: [1, 0, 0], thrust: {k_ahead: 2845.098836676845, k_astern: 2845.098836676845}, time_constant_s: 1.0, speed_min: -16.755160819145562, speed_max: 16.755160819145562}
  - {name: main_starboard, position_m: [-38.0, 8.0, 4.0], direction: [1, 0, 0], thrust: {k_ahead: 2845.098836676845, k_astern: 2845.098836676845}, time_constant_s: 1.0, speed_min: -16.755160819145562, speed_max: 16.755160819145562}

# First-order force RAOs and mean drift from ShipX/VERES, as MSS converted them (Fossen
# axes, SI): config/raos/supply_mss_vessel.json (see config/raos/SOURCE.md).
waves:
  format: mss_json
  file: ../raos/supply_mss_vessel.json

# Wind loads: Blendermann (1994), offshore supply vessel class. The areas and centroids are
# those of MSS's example for this class (illustrative, not measured on this hull).
wind:
  frontal_area_m2: 350.0
  lateral_area_m2: 1100.0
  length_overall_m: 82.8
  lateral_centroid_height_m: 7.0
  lateral_centroid_x_m: 2.5
  coefficients: { model: blendermann, vessel_class: offshore_supply_vessel }

# Sensors (config::sensors). Rates divide every simulation rate the catalogue runs at (10,
# 20, 50, 100 Hz); a scenario raises them by name. Splits of one data-sheet figure into
# white noise and a Gauss-Markov drift, and the correlation times, are ESTIMATES.
sensors:
  - name: gnss_fwd
    type: gnss
    data_sheet: "u-blox ZED-F9P data sheet: horizontal accuracy 1.0 m CEP with SBAS, velocity 0.05 m/s; as a moving base the F9P gives the baseline's heading, 0.4 deg at 1 m baseline (scaling with 1 / baseline: 0.013 deg at 30 m)"
    position_m: [20.0, 0.0, -18.0]     # on the wheelhouse roof
    rate_hz: 5
    horizontal: {white_sigma: 0.3, bias_sigma: 0.8, bias_correlation_s: 300.0}   # m; 1.0 m CEP = 0.85 m per axis
    vertical: {white_sigma: 0.6, bias_sigma: 1.6, bias_correlation_s: 300.0}     # m; ESTIMATE: twice the horizontal
    velocity: {white_sigma: 0.05}
    dual_antenna:
      baseline_m: [-30.0, 0.0, 0.0]    # to gnss_aft
      heading: {white_sigma: 2.3e-4}   # rad (0.013 deg)
  - name: gnss_aft
    type: gnss
    data_sheet: "u-blox ZED-F9P data sheet: horizontal accuracy 1.0 m CEP with SBAS, velocity 0.05 m/s"
    position_m: [-10.0, 0.0, -18.0]
    rate_hz: 5
    horizontal: {white_sigma: 0.3, bias_sigma: 0.8, bias_correlation_s: 300.0}
    vertical: {white_sigma: 0.6, bias_sigma: 1.6, bias_correlation_s: 300.0}
    velocity: {white_sigma: 0.05}
  - name: imu
    type: imu
    data_sheet: "Xsens MTi-630 AHRS, MTi 600-series data sheet: gyro noise density 0.007 deg/s/sqrt(Hz), in-run bias stability 8 deg/h; accelerometer noise density 60 ug/sqrt(Hz), in-run bias stability 10 ug; roll/pitch 0.2 deg RMS"
    position_m: [0.0, 0.0, -5.0]
    rate_hz: 10
    accelerometer: {noise_density: 5.884e-4, bias_sigma: 9.81e-5, bias_correlation_s: 100.0, range: 98.07}
    gyro: {noise_density: 1.2217e-4, bias_sigma: 3.878e-5, bias_correlation_s: 100.0, range: 34.9}
    orientation: {white_sigma: 3.49e-3}
  - name: anemometer
    type: wind_sensor
    data_sheet: "Gill WindSonic data sheet: speed accuracy 2 % at 12 m/s, resolution 0.01 m/s, range 0-60 m/s, output 0.25-4 Hz (a 2-D sensor: its vertical component is ours)"
    position_m: [22.0, 0.0, -25.0]     # mast top above the wheelhouse
    rate_hz: 2
    noise: {white_sigma: 0.24, resolution: 0.01, range: 60.0}   # m/s
