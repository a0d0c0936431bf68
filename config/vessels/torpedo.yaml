# Torpedo: PVS's four-fin variant of the REMUS 100 (L = 1.6 m, diameter 0.19 m), as Fossen's
# Python Vehicle Simulator models it: vehicles/torpedo.py with lib/actuator.py (fin, thruster),
# commit c717e07. SI; CO at the centre of the hull. The hull, its lift and drag, damping and
# propeller are remus100's (see remus100.yaml for each term's source); the differences are
# four tail fins in a cross, each deflected on its own, with lift but no induced drag, and a
# faster shaft (time constant 0.1 s). Checked against PVS: tests/pvs_craft.rs with
# tests/data/torpedo_pvs.json and traj_torpedo_*.
# As PVS (not physical, kept to agree with it): the propeller's advance speed is the speed
# over ground, not through the water, and a tenth of the shaft torque reaches the hull.
name: torpedo
description: >
  Torpedo-shaped AUV after the REMUS 100 (PVS torpedo): prolate spheroid hull of semi-axes
  a = 0.8 m, b = 0.095 m, CG 2 cm below CB, one tail propeller, four independent tail fins.
sources:
  - "T. I. Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Wiley 2021, Section 8.4.2"
  - "PythonVehicleSimulator vehicles/torpedo.py and lib/actuator.py (commit c717e073d7a839dcb5956cf20c595132f1fa249a)"
  - "B. Allen, W. S. Vorus, T. Prestero, Propulsion system performance enhancements on REMUS AUVs, OCEANS 2000"
  - "R. W. Beard, T. W. McLain, Small Unmanned Aircraft: Theory and Practice, Princeton 2012, Section 4.2 (lift and drag of a wing)"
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
  # 2 (0.8) w_pitch M55, M66/1 s with w = sqrt(W (z_g - z_b) / M_ii).
  linear_diagonal: [1.5934146784569005, 3.0233510795768757, 3.0233510795768757, 0.5885193649140638, 10.787267243260233, 7.453979431507365]
  # The surge and sway terms vanish at speed, where the quadratic drag and lift take over:
  # D_ii exp(-3 U_r) (PVS; Fossen 2021, Section 8.4.2).
  linear_speed_fade: {rate_s_per_m: 3.0, dofs: [1, 2]}
  # The hull as a wing of span b = D = 0.19 m and area S = 0.7 L D = 0.2128 m^2 in the angle
  # of attack atan2(w_r, u_r): C_L = C_L_alpha alpha (C_L_alpha from the aspect ratio),
  # C_D = CD_0 + C_L^2 / (pi 0.7 AR), CD_0 = 0.42 pi b^2 / S with b = D/2 (Allen et al.'s
  # C_d = 0.42 on the frontal area): the surge drag at alpha = 0 is 1/2 rho S CD_0 U_r^2.
  hull_lift_drag:
    span_m: 0.19
    area_m2: 0.2128
    cd_0: 0.05595961914206819
    oswald_efficiency: 0.7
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
  # Propeller D = 0.14 m (5.5 in), 3 blades, blade-area ratio 0.718: Wageningen K_T, K_Q at
  # J = 0 (0.4566, 0.0700) and at the design point J = 0.6632 (2.5 m/s at 1525 rpm: 0.1798,
  # 0.0312), linear in between (PVS, from MSS wageningen.m); wake fraction 0.056
  # (V_a = 0.944 U), thrust deduction 0.1 (Allen et al.). 1525 rpm = 159.70 rad/s; shaft
  # time constant 0.1 s (PVS torpedo's thruster).
  - name: propeller
    position_m: [-0.8, 0.0, 0.0]
    direction: [1.0, 0.0, 0.0]
    thrust:
      propeller:
        diameter_m: 0.14
        kt_bollard: 0.4566
        kt_design: 0.1798
        kq_bollard: 0.0700
        kq_design: 0.0312
        j_design: 0.6632
        wake_fraction: 0.056
        thrust_deduction: 0.1
        # PVS: roll moment K = Q / 10, "scaled down by a factor of 10 to match experimental results".
        torque_moment_scale: 0.1
        advance_speed: speed_over_ground
    time_constant_s: 0.1
    speed_min: -159.69762655748116
    speed_max: 159.69762655748116

fins:
  # PVS lib/actuator.py fin(S_fin = 0.00665 m^2, C_L, x = -0.8 m, c = 0.1 m, angle): the centre
  # of pressure 0.1 m off the axis at the tail, lift 1/2 rho U^2 S_fin C_L delta normal to the
  # fin, U in the plane the fin turns in; no induced drag. Limit 15 deg, time constant 0.1 s.
  # Inputs in PVS's order: top rudder, bottom rudder, then the stern plane PVS calls "Star"
  # (at y = -0.1, port side in FRD) and the one it calls "Port" (at y = +0.1, starboard).
  # A turn to starboard is [+d, -d] on the rudders, bow down [-ds, +ds] on the stern planes.
  - name: top_rudder          # PVS angle 270: at z = -0.1, lift -y for delta > 0
    position_m: [-0.8, 0.0, -0.1]
    span_axis: [0.0, 0.0, 1.0]
    lift_direction: [0.0, -1.0, 0.0]
    area_m2: 0.00665
    lift_slope_per_rad: 0.5
    max_angle_deg: 15
    time_constant_s: 0.1
    induced_drag: false
  - name: bottom_rudder       # PVS angle 90: at z = +0.1, lift +y for delta > 0
    position_m: [-0.8, 0.0, 0.1]
    span_axis: [0.0, 0.0, 1.0]
    lift_direction: [0.0, 1.0, 0.0]
    area_m2: 0.00665
    lift_slope_per_rad: 0.5
    max_angle_deg: 15
    time_constant_s: 0.1
    induced_drag: false
  - name: port_stern_plane    # PVS "Star", angle 180: at y = -0.1, lift +z for delta > 0
    position_m: [-0.8, -0.1, 0.0]
    span_axis: [0.0, 1.0, 0.0]
    lift_direction: [0.0, 0.0, 1.0]
    area_m2: 0.00665
    lift_slope_per_rad: 0.7
    max_angle_deg: 15
    time_constant_s: 0.1
    induced_drag: false
  - name: starboard_stern_plane   # PVS "Port", angle 0: at y = +0.1, lift -z for delta > 0
    position_m: [-0.8, 0.1, 0.0]
    span_axis: [0.0, 1.0, 0.0]
    lift_direction: [0.0, 0.0, -1.0]
    area_m2: 0.00665
    lift_slope_per_rad: 0.7
    max_angle_deg: 15
    time_constant_s: 0.1
    induced_drag: false
