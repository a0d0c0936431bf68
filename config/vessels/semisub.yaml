# Semisubmersible drilling rig for dynamic positioning (DP), as Fossen's Python Vehicle
# Simulator models it: vehicles/semisub.py, commit c717e07, a linear 6-DOF low-speed model
#   M nu_r_dot + D nu_r + G eta = tau,
# no Coriolis or centripetal terms (C_RB = C_A = 0), the current acting through the damping
# alone. SI, with the propeller speeds in rpm (the thrusters' speed unit here). PVS gives
# M_RB, M_A, D and G as matrices, in units of 1e10 (D: 1e9); they are copied below as
# numbers, the rigid body written as its mass, CG and inertia about CO (which give back
# PVS's M_RB). Checked against PVS: tests/pvs_craft.rs with tests/data/semisub_pvs.json
# and traj_semisub_*.
# The length L = 84.6 m is the pontoons'; the main propellers' yaw arm is L/2 = 42.3 m, as PVS
# has it (on a real rig the propellers sit at the pontoons' sides, about 30-40 m apart).
name: semisub
description: >
  DP semisubmersible (PVS semisub), 27,000 t: two pontoons 84.6 m long, four tunnel thrusters
  and two main propellers; a linear model for station keeping at low speed.
sources:
  - "T. I. Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed., Wiley 2021, Chapter 7 (linear DP models)"
  - "PythonVehicleSimulator vehicles/semisub.py (commit c717e073d7a839dcb5956cf20c595132f1fa249a)"
attitude: euler
water_density_kg_m3: 1025
gravity_mps2: 9.81

rigid_body:
  # PVS M_RB = 1e10 [[0.0027, 0, 0, 0, -0.0530, 0], [0, 0.0027, 0, 0.0530, 0, -0.0014],
  #   [0, 0, 0.0027, 0, 0.0014, 0], [0, 0.0530, 0, 3.4775, 0, -0.0265],
  #   [-0.0530, 0, 0.0014, 0, 3.8150, 0], [0, -0.0014, 0, -0.0265, 0, 3.7192]]:
  # m = 2.7e7 kg, m z_g = -5.3e8 kg m (z_g = -19.63 m), m x_g = -1.4e7 kg m (x_g = -0.5185 m).
  mass_kg: 2.7e7
  cg_m: [-0.5185185185185185, 0.0, -19.62962962962963]
  inertia_about: co
  inertia_kg_m2:
    - [3.4775e10, 0.0, -0.0265e10]
    - [0.0, 3.8150e10, 0.0]
    - [-0.0265e10, 0.0, 3.7192e10]
  coriolis: neglected

added_mass:
  matrix:
    - [0.0017e10, 0.0, 0.0, 0.0, -0.0255e10, 0.0]
    - [0.0, 0.0042e10, 0.0, 0.0365e10, 0.0, 0.0]
    - [0.0, 0.0, 0.0021e10, 0.0, 0.0, 0.0]
    - [0.0, 0.0365e10, 0.0, 1.3416e10, 0.0, 0.0]
    - [-0.0255e10, 0.0, 0.0, 0.0, 2.2267e10, 0.0]
    - [0.0, 0.0, 0.0, 0.0, 0.0, 3.2049e10]
  coriolis: neglected

damping:
  linear:
    - [0.0004e9, 0.0, 0.0, 0.0, -0.0085e9, 0.0]
    - [0.0, 0.0003e9, 0.0, 0.0067e9, 0.0, -0.0002e9]
    - [0.0, 0.0, 0.0034e9, 0.0, 0.0017e9, 0.0]
    - [0.0, 0.0067e9, 0.0, 4.8841e9, 0.0, -0.0034e9]
    - [-0.0085e9, 0.0, 0.0017e9, 0.0, 7.1383e9, 0.0]
    - [0.0, -0.0002e9, 0.0, -0.0034e9, 0.0, 0.8656e9]

restoring:
  surface:
    matrix:
      - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      - [0.0, 0.0, 0.0006e10, 0.0, 0.0, 0.0]
      - [0.0, 0.0, 0.0, 1.4296e10, 0.0, 0.0]
      - [0.0, 0.0, 0.0, 0.0, 2.6212e10, 0.0]
      - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]

thrusters:
  # PVS: thrust K n|n| with n in rpm, K = 3.5 N/rpm^2 (bow tunnel thrusters #1, #2), 25 N/rpm^2
  # (aft tunnel thrusters #3, #4 and the main propellers), the same both ways; |n| <= 160 rpm
  # (tunnel), 250 rpm (main); first-order
  # shaft time constant 1 s. Tunnel thrusters push to starboard at x = 30, 20, -20, -30 m;
  # the main propellers push ahead at y = +42.3 m (#5, PVS's "right pontoon") and -42.3 m.
  # On the waterline (z = 0): PVS's thrust has no roll or pitch moment.
  - {name: tunnel_1, position_m: [30.0, 0.0, 0.0], direction: [0.0, 1.0, 0.0], thrust: {k_ahead: 3.5, k_astern: 3.5}, time_constant_s: 1.0, speed_min: -160.0, speed_max: 160.0}
  - {name: tunnel_2, position_m: [20.0, 0.0, 0.0], direction: [0.0, 1.0, 0.0], thrust: {k_ahead: 3.5, k_astern: 3.5}, time_constant_s: 1.0, speed_min: -160.0, speed_max: 160.0}
  - {name: tunnel_3, position_m: [-20.0, 0.0, 0.0], direction: [0.0, 1.0, 0.0], thrust: {k_ahead: 25.0, k_astern: 25.0}, time_constant_s: 1.0, speed_min: -160.0, speed_max: 160.0}
  - {name: tunnel_4, position_m: [-30.0, 0.0, 0.0], direction: [0.0, 1.0, 0.0], thrust: {k_ahead: 25.0, k_astern: 25.0}, time_constant_s: 1.0, speed_min: -160.0, speed_max: 160.0}
  - {name: main_starboard, position_m: [0.0, 42.3, 0.0], direction: [1.0, 0.0, 0.0], thrust: {k_ahead: 25.0, k_astern: 25.0}, time_constant_s: 1.0, speed_min: -250.0, speed_max: 250.0}
  - {name: main_port, position_m: [0.0, -42.3, 0.0], direction: [1.0, 0.0, 0.0], thrust: {k_ahead: 25.0, k_astern: 25.0}, time_constant_s: 1.0, speed_min: -250.0, speed_max: 250.0}
