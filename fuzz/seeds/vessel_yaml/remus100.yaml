# REMUS 100 AUV (L = 1.6 m, diameter 0.19 m), as Fossen's Python Vehicle Simulator models
# it: vehicles/remus100.py, commit c717e07 (matrices listed in
# tests/data/reference/fossen/other_vessels_matrices_pvs.json). SI; CO at the centre of the hull.
# The tail rudder and stern planes are PVS's (lift 1/2 rho U^2 A C_L delta, induced drag
# 1/2 rho U^2 A C_L delta^2); not modelled here: the advance-ratio dependence of the
# propeller and the hull's own lift (PVS forceLiftDrag).
name: remus100
description: >
  REMUS 100 torpedo AUV: a prolate spheroid of semi-axes a = 0.8 m, b = 0.095 m (mass of
  the displaced water), CG 2 cm below CB, one tail propeller.
sources:
  - "T. I. Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Wiley 2021, Section 8.4.2"
  - "PythonVehicleSimulator vehicles/remus100.py (commit c717e073d7a839dcb5956cf20c595132f1fa249a)"
  - "B. Allen, W. S. Vorus, T. Prestero, Propulsion system performance enhancements on REMUS AUVs, OCEANS 2000"
attitude: quaternion
water_density_kg_m3: 1026
gravity_mps2: 9.81

rigid_body:
  # m = 4/3 pi rho a b^2; about CG: Ix = 2/5 m b^2, Iy = Iz = 1/5 m (a^2 + b^2).
  mass_kg: 31.029384975800244
  cg_m: [0.0, 0.0, 0.02]
  inertia_about: cg
  inertia_kg_m2:
    - [0.11201607976263889, 0.0, 0.0]
    - [0.0, 4.027769316783751, 0.0]
    - [0.0, 0.0, 4.027769316783751]

added_mass:
  # Lamb's k-factors of the spheroid: [m k1, m k2, m k2, 0.3 Ix, k' Iy, k' Iy].
  diagonal: [0.8389085933377652, 29.43763661573727, 29.43763661573727, 0.03360482392879167, 3.4262101147236135, 3.4262101147236135]
  # As PVS: the Munk moments (pitch from u and w, yaw from u and v) are neglected, with
  # their transposes so that C_A stays skew-symmetric. A finless torpedo hull is
  # directionally unstable; PVS's fins and this choice keep the model usable.
  neglect_coriolis: [[5, 1], [5, 3], [6, 1], [6, 2]]

damping:
  # PVS's low-speed linear damping: M11/20 s, M22/20 s, M33/20 s, 2 (0.3) w_roll M44,
  # 2 (0.8) w_pitch M55, M66/1 s with w = sqrt(W (z_g - z_b) / M_ii). PVS fades the surge
  # and sway terms out as exp(-3 U_r); kept constant here (they are small at speed).
  linear_diagonal: [1.5934146784569005, 3.0233510795768757, 3.0233510795768757, 0.5885193649140638, 10.787267243260233, 7.453979431507365]
  # Surge drag 1/2 rho S CD_0 |u| u, S = 0.7 L D, CD_0 = 0.42 pi b^2 / S (Allen et al.).
  quadratic_diagonal: [6.108910167110673, 0.0, 0.0, 0.0, 0.0, 0.0]
  # Cross-flow drag as PVS: crossFlowDrag(L, diam, diam, nu_r), rho = 1026, 21 stations.
  cross_flow:
    length_m: 1.6
    draft_m: 0.19
    beam_m: 0.19
    strips: 20
    rule: pvs_stations

restoring:
  # Neutrally buoyant: W = B = m g, CB at CO.
  underwater:
    weight_n: 304.3982666126004
    buoyancy_n: 304.3982666126004
    cb_m: [0.0, 0.0, 0.0]

thrusters:
  # Propeller D = 0.14 m, thrust deduction 0.1: f = (1 - t) rho D^4 KT n_rps^2. Ahead KT is
  # Wageningen KT at the design advance ratio (0.6632: 2.5 m/s at 1525 rpm) = 0.1798,
  # astern the bollard value KT_0 = 0.4566 (PVS's values), converted to N/(rad/s)^2.
  # 1525 rpm = 159.70 rad/s; shaft time constant 1 s.
  - name: propeller
    position_m: [-0.8, 0.0, 0.0]
    direction: [1.0, 0.0, 0.0]
    thrust: {k_ahead: 0.0016155930030022324, k_astern: 0.004102779561572966}
    time_constant_s: 1.0
    speed_min: -159.69762655748116
    speed_max: 159.69762655748116

fins:
  # PVS: fin area S_fin = 0.00665 m^2, two fins per pair (A = 2 S_fin), both pairs at the
  # tail (x = -a = -0.8 m), deflection limit 15 deg, time constant 0.1 s.
  # Rudder: lift across the hull, -y for a positive deflection, so that the yaw moment
  # x_r Y_r is positive (a turn to starboard) as in PVS; flow speed sqrt(u_r^2 + v_r^2).
  - name: rudder
    position_m: [-0.8, 0.0, 0.0]
    span_axis: [0.0, 0.0, 1.0]
    lift_direction: [0.0, -1.0, 0.0]
    area_m2: 0.0133
    lift_slope_per_rad: 0.5
    max_angle_deg: 15
    time_constant_s: 0.1
  # Stern planes: lift -z (up) for a positive deflection, pitching the bow down
  # (M = -x_s Z_s < 0); flow speed sqrt(u_r^2 + w_r^2).
  - name: stern_planes
    position_m: [-0.8, 0.0, 0.0]
    span_axis: [0.0, 1.0, 0.0]
    lift_direction: [0.0, 0.0, -1.0]
    area_m2: 0.0133
    lift_slope_per_rad: 0.7
    max_angle_deg: 15
    time_constant_s: 0.1

# Sensors (config::sensors). Rates divide every simulation rate the catalogue runs at (10,
# 20, 50, 100 Hz); a scenario raises them by name. Splits of one data-sheet figure into
# parts, and the correlation times, are ESTIMATES.
sensors:
  - name: imu
    type: imu
    data_sheet: "Xsens MTi-630 AHRS, MTi 600-series data sheet: gyro noise density 0.007 deg/s/sqrt(Hz), in-run bias stability 8 deg/h; accelerometer noise density 60 ug/sqrt(Hz), in-run bias stability 10 ug; roll/pitch 0.2 deg RMS"
    position_m: [0.1, 0.0, 0.0]
    rate_hz: 10
    accelerometer: {noise_density: 5.884e-4, bias_sigma: 9.81e-5, bias_correlation_s: 100.0, range: 98.07}
    gyro: {noise_density: 1.2217e-4, bias_sigma: 3.878e-5, bias_correlation_s: 100.0, range: 34.9}
    orientation: {white_sigma: 3.49e-3}
  - name: depth
    type: pressure
    data_sheet: "Keller Series 33X, 0-20 bar abs: accuracy 0.05 %FS (1000 Pa), resolution 0.002 %FS (40 Pa)"
    position_m: [-0.3, 0.0, 0.05]
    rate_hz: 10
    noise: {white_sigma: 20.0, turn_on_bias_sigma: 1000.0, resolution: 40.0}   # Pa; white part ESTIMATE
  - name: dvl
    type: dvl
    data_sheet: "Teledyne RDI Workhorse Navigator 1200 kHz: bottom-track altitude 0.5-30 m, long-term accuracy 0.2 % +- 1 mm/s, single-ping standard deviation about 3 mm/s at 1 m/s"
    position_m: [0.2, 0.0, 0.08]       # looking down (the model measures over ground in its axes)
    rate_hz: 5
    noise: {white_sigma: 3.0e-3, scale_factor_sigma: 2.0e-3, turn_on_bias_sigma: 1.0e-3}   # m/s
    min_range_m: 0.5
    max_range_m: 30.0
  - name: gnss
    type: gnss
    data_sheet: "u-blox ZED-F9P data sheet: horizontal position accuracy 1.5 m CEP (standalone), velocity 0.05 m/s; a fix only while the antenna is out of the water"
    position_m: [-0.4, 0.0, -0.2]      # antenna mast
    rate_hz: 5
    horizontal: {white_sigma: 0.4, bias_sigma: 1.2, bias_correlation_s: 300.0}
    vertical: {white_sigma: 0.8, bias_sigma: 2.4, bias_correlation_s: 300.0}
    velocity: {white_sigma: 0.05}
