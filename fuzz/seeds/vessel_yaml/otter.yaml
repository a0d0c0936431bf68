# Maritime Robotics Otter USV (L = 2.0 m, B = 1.08 m), as Fossen's Python Vehicle Simulator
# (PVS) models it: vehicles/otter.py, class otter(), default constructor, commit c717e07
# (tests/data/reference/fossen/otter_matrices_pvs.json lists the parameters and matrices).
# Units: SI (kg, m, s, N, rad/s); matrices about CO (midships, waterline), BODY x fwd,
# y stbd, z down. Every number below is PVS's, or derived from PVS's parameters as noted.
name: otter
description: >
  Otter USV, 55 kg hull with a 25 kg payload at [0.05, 0, -0.35] m, two fixed propellers
  at y = -+0.395 m. PVS defaults.
sources:
  - "T. I. Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Wiley 2021"
  - "PythonVehicleSimulator vehicles/otter.py (commit c717e073d7a839dcb5956cf20c595132f1fa249a)"
attitude: euler
water_density_kg_m3: 1025
gravity_mps2: 9.81

rigid_body:
  # Hull 55 kg with CG at [0.2, 0, -0.2] plus payload 25 kg at [0.05, 0, -0.35]:
  # m = 80 kg, r_g = (55 [0.2,0,-0.2] + 25 [0.05,0,-0.35]) / 80.
  mass_kg: 80.0
  cg_m: [0.153125, 0.0, -0.246875]
  # PVS's Ig = 55 diag(R44^2, R55^2, R66^2) - 55 S(r_g)^2 - 25 S(r_p)^2 with R44 = 0.4 B,
  # R55 = R66 = 0.25 L; PVS uses it as the inertia about the (combined) CG:
  # M_RB = H(r_g)^T blockdiag(m I, Ig) H(r_g).
  inertia_about: cg
  inertia_kg_m2:
    - [16.678919609375, 0.0, 2.516650390625]
    - [0.0, 21.51669921875, 0.0]
    - [2.516650390625, 0.0, 15.102099609375]
  coriolis: linear_velocity_independent

added_mass:
  # -[X_udot, Y_vdot, Z_wdot, K_pdot, M_qdot, N_rdot] = [0.1 m_hull, 1.5 m_hull, 1.0 m_hull,
  # 0.2 Ig_xx, 0.8 Ig_yy, 1.7 Ig_zz] ("best practice" values in PVS), kg and kg m^2.
  diagonal: [5.5, 82.5, 55.0, 3.3357839218750005, 17.213359375, 25.673569335937497]

damping:
  # -[X_u, Y_v, Z_w, K_p, M_q, N_r]: X_u = 24.4 g / U_max (U_max = 6 kn),
  # Y_v = M22 / T_sway (1 s), Z_w, K_p, M_q from relative damping 0.3, 0.2, 0.4 at the
  # heave, roll and pitch natural frequencies, N_r = M66 / T_yaw (1 s).
  linear_diagonal:
    [77.55443234836703, 162.5, 605.4038837833798, 62.06541637735884, 266.59700215092255, 42.65145019531249]
  # PVS's nonlinear yaw damping: N = -10 N_r... i.e. -(10 * 42.6514...) |r| r, N m s^2.
  quadratic_diagonal: [0.0, 0.0, 0.0, 0.0, 0.0, 426.5145019531249]
  # Strip-theory cross-flow drag over L = 2 m with one pontoon's beam (0.25 m) and the
  # draft T = V / (2 Cb B_pont L), Cb = 0.4; Hoerner's Cd_2D(B/2T). PVS sums 21 stations
  # with rho = 1026 in crossFlowDrag (1025 elsewhere); both kept to reproduce it.
  cross_flow:
    length_m: 2.0
    draft_m: 0.19512195121951217
    beam_m: 0.25
    strips: 20
    rule: pvs_stations
    water_density_kg_m3: 1026

restoring:
  # Two pontoons: A_wp = 2 Cw L B_pont = 0.75 m^2 (Cw = 0.75), V = 80/1025 m^3,
  # GM_T, GM_L from PVS's KB, BM_T = I_T/V, BM_L = I_L/V and KG = T - z_g; centre of
  # flotation at x = -0.2 m.
  surface:
    waterplane_area_m2: 0.75
    displacement_m3: 0.07804878048780488
    gm_t_m: 1.2325002449912894
    gm_l_m: 3.111255081300813
    lcf_m: -0.2
  # PVS adds the payload's weight as a separate load (its g_0) on top of G eta, although
  # V already includes the payload: the Otter sits ~5 cm deeper and trims ~2.3 deg by the
  # bow. Kept to reproduce PVS (it also adds ~10 N of surge force at steady speed).
  extra_weights:
    - mass_kg: 25.0
      position_m: [0.05, 0.0, -0.35]

thrusters:
  # Bollard pull 24.4 kgf ahead and 13.6 kgf astern at the speed limits, two propellers:
  # K = 0.02216/2 and 0.01289/2 N/(rad/s)^2, n_max = sqrt(0.5 24.4 g / k_ahead),
  # n_min = -sqrt(0.5 13.6 g / k_astern). Shaft time constant 0.1 s. PVS gives no x
  # position (only the lever arms); -1.0 m (the stern) is used, z = 0 as in PVS.
  - name: port
    position_m: [-1.0, -0.395, 0.0]
    direction: [1.0, 0.0, 0.0]
    thrust: {k_ahead: 0.01108, k_astern: 0.006445}
    time_constant_s: 0.1
    speed_min: -101.73666550381692
    speed_max: 103.93086427398005
  - name: starboard
    position_m: [-1.0, 0.395, 0.0]
    direction: [1.0, 0.0, 0.0]
    thrust: {k_ahead: 0.01108, k_astern: 0.006445}
    time_constant_s: 0.1
    speed_min: -101.73666550381692
    speed_max: 103.93086427398005

# Wave excitation. No hydrodynamic code was run for the Otter; its pontoons are short
# against the waves it meets (a 2 m hull, wavelengths of 10 m and more), so the
# Froude-Krylov force of the undisturbed incident wave is the leading first-order load:
# two boxes with each pontoon's waterplane (beam Cw B_pont = 0.75 x 0.25 = 0.1875 m) and
# displacement (draft Cb/Cw T = 0.4/0.75 x 0.195 = 0.104 m), centred at the LCF. Diffraction
# and radiation are neglected, so there is no mean drift.
waves:
  format: froude_krylov_pontoons
  rho_kg_m3: 1025.0
  g_mps2: 9.81
  pontoons:
    - { length_m: 2.0, beam_m: 0.1875, draft_m: 0.104, x_m: -0.2, y_m: -0.395 }
    - { length_m: 2.0, beam_m: 0.1875, draft_m: 0.104, x_m: -0.2, y_m: 0.395 }

# Wind loads. ESTIMATE: PVS and MSS have no wind model for the Otter. Projected areas above
# the waterline from the hull (2.0 x 1.08 m, ~0.2 m freeboard) and its payload and
# electronics box; Blendermann's (1994) speed-boat coefficients.
wind:
  frontal_area_m2: 0.35
  lateral_area_m2: 0.65
  length_overall_m: 2.0
  lateral_centroid_height_m: 0.25
  lateral_centroid_x_m: 0.0
  coefficients: { model: blendermann, vessel_class: speed_boat }

# Sensors (config::sensors). Rates are the outputs configured here, chosen to divide every
# simulation rate the catalogue runs at (10, 20, 50, 100 Hz); a scenario raises them by
# name, e.g. `sensors: [{name: imu, rate_hz: 50}]`. Splits of one data-sheet figure into
# white noise and a Gauss-Markov drift, and the correlation times, are ESTIMATES (data
# sheets give the totals only).
sensors:
  - name: imu
    type: imu
    data_sheet: "Xsens MTi-630 AHRS, MTi 600-series data sheet: gyro noise density 0.007 deg/s/sqrt(Hz), in-run bias stability 8 deg/h, range 2000 deg/s; accelerometer noise density 60 ug/sqrt(Hz), in-run bias stability 10 ug, range 10 g; roll/pitch 0.2 deg RMS (dynamic)"
    position_m: [0.2, 0.0, -0.25]
    rpy_deg: [0.0, 0.0, 0.0]
    rate_hz: 10
    accelerometer:
      noise_density: 5.884e-4          # 60 ug/sqrt(Hz) x 9.80665e-6, m/s^2/sqrt(Hz)
      bias_sigma: 9.81e-5              # 10 ug, m/s^2
      bias_correlation_s: 100.0        # ESTIMATE
      range: 98.07                     # 10 g
    gyro:
      noise_density: 1.2217e-4         # 0.007 deg/s/sqrt(Hz), rad/s/sqrt(Hz)
      bias_sigma: 3.878e-5             # 8 deg/h, rad/s
      bias_correlation_s: 100.0        # ESTIMATE
      range: 34.9                      # 2000 deg/s
    orientation: {white_sigma: 3.49e-3}   # 0.2 deg, rad (the data sheet's heading: 1 deg)
  - name: gnss
    type: gnss
    data_sheet: "u-blox ZED-F9P data sheet: horizontal position accuracy 1.5 m CEP (PVT, standalone), velocity accuracy 0.05 m/s, navigation rate up to 20 Hz"
    position_m: [-0.3, 0.0, -0.8]      # antenna on the mast
    rate_hz: 5
    horizontal: {white_sigma: 0.4, bias_sigma: 1.2, bias_correlation_s: 300.0}   # m; 1.5 m CEP = 1.27 m per axis
    vertical: {white_sigma: 0.8, bias_sigma: 2.4, bias_correlation_s: 300.0}     # m; ESTIMATE: twice the horizontal
    velocity: {white_sigma: 0.05}      # m/s
  - name: compass
    type: magnetometer
    data_sheet: "PNI RM3100 data sheet: noise 15 nT (200 cycle counts), resolution 13 nT, range 800 uT"
    position_m: [0.5, 0.0, -0.3]
    rate_hz: 10
    noise: {white_sigma: 1.5e-8, resolution: 1.3e-8, range: 8.0e-4}   # T
    hard_iron_t: [0.0, 0.0, 0.0]
