# WAM-V 16 (the RobotX / VRX catamaran), from the parameters VRX publishes for its Gazebo model
# (github.com/osrf/vrx, vrx_urdf): wamv_description/urdf/wamv_base.urdf.xacro (mass and inertia,
# "from WAM-V spec sheet"), wamv_gazebo/urdf/dynamics/wamv_gazebo_dynamics_plugin.xacro (vrx::Surface
# buoyancy of the two hulls, vrx::SimpleHydrodynamics added mass and drag),
# wamv_gazebo/urdf/thruster_layouts/wamv_aft_thrusters.xacro with thrusters/engine.xacro and
# wamv_gazebo_thruster_config.xacro (the two aft engines). SI. VRX's base_link is FLU (z up);
# here FRD about the same origin, CO = base_link, on the waterline plane of the buoyancy points.
#
# What this simulator adds to VRX's model: the hydrodynamic loads in the velocity through the
# water nu_r (VRX's drag acts on the velocity over ground: a current moves nothing there), the
# rigid body's Coriolis terms in the same equations, and, when a vessel file gives them, wave
# excitation and drift from RAOs and wind coefficients (VRX: buoyancy at four points on the wave
# height, and a separate USVWind plugin). What it simplifies: VRX's buoyancy is nonlinear (the
# circle segment under water at each point), here it is G linearised at VRX's own equilibrium
# draft. Left out by both: added mass (VRX's is zero), cross-flow drag, shaft dynamics (VRX
# commands thrust, clamped).
name: wamv
description: >
  WAM-V 16 catamaran of RobotX and VRX: 180 kg, two 4.9 m hulls 2.06 m apart, two aft
  azimuthing outboard thrusters (VRX's default `aft` layout).
sources:
  - "osrf/vrx: vrx_urdf/wamv_description/urdf/wamv_base.urdf.xacro (mass 180 kg, inertia 120, 393, 446 kg m^2)"
  - "osrf/vrx: vrx_urdf/wamv_gazebo/urdf/dynamics/wamv_gazebo_dynamics_plugin.xacro (hull_length 4.9 m, hull_radius 0.213 m, buoyancy points (0.6, +-1.03, 0) and (-1.4, +-1.03, 0); xU 51.3, xUU 72.4, yV 40, zW 500, kP 100, mQ 100, nR 400, added mass 0)"
  - "osrf/vrx: vrx_gz/src/Surface.cc (buoyancy per point: circle segment x hull_length / points x g x 997.7735 kg/m^3)"
  - "osrf/vrx: vrx_urdf/wamv_gazebo/urdf/thruster_layouts/wamv_aft_thrusters.xacro, wamv_description/urdf/thrusters/engine.xacro, wamv_gazebo_thruster_config.xacro (engine joints at (-2.373776, +-1.027135, 0.318237), propeller joint (-0.278156, 0, -0.509371) below it; max_thrust_cmd = (xU + xUU v_max) v_max / 2, v_max = 7.71667 m/s)"
attitude: euler
water_density_kg_m3: 997.7735
gravity_mps2: 9.81

rigid_body:
  # CG at base_link (VRX gives no inertial origin), inertia about it.
  mass_kg: 180.0
  cg_m: [0.0, 0.0, 0.0]
  inertia_about: cg
  inertia_kg_m2:
    - [120.0, 0.0, 0.0]
    - [0.0, 393.0, 0.0]
    - [0.0, 0.0, 446.0]

added_mass:
  # VRX: xDotU = yDotV = nDotR = 0 (and no others).
  diagonal: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]

damping:
  # VRX SimpleHydrodynamics: -(X_u + X_uu |u|) u, ... on each DOF (FLU and FRD agree on diagonals).
  linear_diagonal: [51.3, 40.0, 500.0, 100.0, 100.0, 400.0]
  quadratic_diagonal: [72.4, 0.0, 0.0, 0.0, 0.0, 0.0]

restoring:
  # VRX Surface: each of 4 points carries hull_length/2 of a hull of radius r = 0.213 m, buoyancy
  # rho g (L/2) A_seg(h), A_seg the circle segment under water at depth h. In equilibrium
  # 4 rho g (L/2) A_seg = m g: h = 0.0796 m, half chord w = sqrt(2 r h - h^2) = 0.1661 m. Linearised
  # there: k = rho g (L/2) 2 w = 7964.14 N/m per point; G33 = 4 k, G44 = 4 k 1.03^2,
  # G55 = 2 k (0.6^2 + 1.4^2), G35 = G53 = -sum k x_i = 1.6 k. VRX's points sit 0.4 m aft of its CG on
  # average, so VRX's WAM-V trims by the bow to balance them; here eta = 0 is taken as the
  # equilibrium (level).
  surface:
    matrix:
      - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      - [0.0, 0.0, 31856.553047730307, 0.0, 12742.621219092121, 0.0]
      - [0.0, 0.0, 0.0, 33796.61712833708, 0.0, 0.0]
      - [0.0, 0.0, 12742.621219092121, 0.0, 36953.601535367154, 0.0]
      - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]

thrusters:
  # VRX's thrusters take a thrust command (N) clamped to max_thrust_cmd = 2353.53 N each (the thrust
  # that holds v_max = 7.71667 m/s against its drag, halved). Here the thruster's "speed" is that
  # command in N and the thrust equals it (a table), with no shaft lag, as VRX. Propellers at the
  # engine joint plus the propeller joint's offset, FLU (-2.651932, +-1.027135, -0.191134) -> FRD.
  # Azimuth: VRX's engine joint turns +-180 deg at up to 10 rad/s; 360 deg/s here (ESTIMATE: the
  # largest rate a vessel file takes).
  - name: left
    position_m: [-2.651932, -1.027135, 0.191134]
    azimuth: {rate_limit_deg_s: 360.0, range_deg: [-180.0, 180.0]}
    thrust: {speed: [-2353.53383667818, 2353.53383667818], thrust_n: [-2353.53383667818, 2353.53383667818]}
    time_constant_s: 0.0
    speed_min: -2353.53383667818
    speed_max: 2353.53383667818
  - name: right
    position_m: [-2.651932, 1.027135, 0.191134]
    azimuth: {rate_limit_deg_s: 360.0, range_deg: [-180.0, 180.0]}
    thrust: {speed: [-2353.53383667818, 2353.53383667818], thrust_n: [-2353.53383667818, 2353.53383667818]}
    time_constant_s: 0.0
    speed_min: -2353.53383667818
    speed_max: 2353.53383667818
