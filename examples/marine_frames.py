"""REP 103 (ENU world, FLU body) <-> Fossen's NED/FRD, for the example controllers.

Pure Python, no ROS import: the rclpy nodes and the cyclonedds test harness both call it,
so the control laws only ever see NED/FRD, SI units and radians (physics.md section 1):
(x, y, z)_ENU = (E, N, -D) and (x, y, z)_FLU = (x, -y, -z)_FRD, the same flips for
velocities, forces and moments.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def wrap_pi(angle_rad: float) -> float:
    """Angle folded into [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """ZYX yaw of a unit quaternion, rad (in the frame the quaternion is written in)."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


@dataclass(frozen=True)
class HorizontalState:
    """What a surface-vessel controller needs, in NED/FRD: eta = (N, E, psi), nu = (u, v, r)."""

    north_m: float
    east_m: float
    psi_rad: float
    u_mps: float
    v_mps: float
    r_radps: float


def state_from_enu_flu(position_xyz, orientation_xyzw, linear_xyz, angular_xyz) -> HorizontalState:
    """Odometry in ENU (pose) / FLU (twist), as the simulator publishes by default, to NED/FRD.

    The ENU yaw is measured from East counter-clockwise; the NED heading psi from North
    clockwise: psi = pi/2 - yaw_enu.
    """
    yaw_enu = yaw_from_quaternion(*orientation_xyzw)
    return HorizontalState(
        north_m=position_xyz[1],
        east_m=position_xyz[0],
        psi_rad=wrap_pi(0.5 * math.pi - yaw_enu),
        u_mps=linear_xyz[0],
        v_mps=-linear_xyz[1],
        r_radps=-angular_xyz[2],
    )


def state_from_ned_frd(position_xyz, orientation_xyzw, linear_xyz, angular_xyz) -> HorizontalState:
    """Odometry already in NED/FRD (the simulator's `frames: ned` switch)."""
    return HorizontalState(
        north_m=position_xyz[0],
        east_m=position_xyz[1],
        psi_rad=wrap_pi(yaw_from_quaternion(*orientation_xyzw)),
        u_mps=linear_xyz[0],
        v_mps=linear_xyz[1],
        r_radps=angular_xyz[2],
    )


def frd_to_flu(force_xyz, torque_xyz):
    """A body wrench FRD -> FLU (or back: the map is its own inverse)."""
    fx, fy, fz = force_xyz
    tx, ty, tz = torque_xyz
    return (fx, -fy, -fz), (tx, -ty, -tz)


@dataclass(frozen=True)
class State6:
    """What an underwater-vehicle controller needs, in NED/FRD: depth and the zyx angles from
    the attitude, and the body rates (plus the horizontal state)."""

    horizontal: HorizontalState
    down_m: float
    phi_rad: float
    theta_rad: float
    w_mps: float
    p_radps: float
    q_radps: float


def _rotation(x, y, z, w):
    """The rotation matrix of a unit quaternion (body -> world)."""
    return (
        (1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
        (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
        (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)),
    )


def state6_from_enu_flu(position_xyz, orientation_xyzw, linear_xyz, angular_xyz) -> State6:
    """Odometry in ENU/FLU to NED/FRD, all six degrees of freedom: R_ned_frd = A R_enu_flu B
    with A = [[0,1,0],[1,0,0],[0,0,-1]] (ENU -> NED) and B = diag(1,-1,-1) (FRD -> FLU)."""
    r = _rotation(*orientation_xyzw)
    a = ((0, 1, 0), (1, 0, 0), (0, 0, -1))
    b = (1, -1, -1)
    ned = [[sum(a[i][k] * r[k][j] for k in range(3)) * b[j] for j in range(3)] for i in range(3)]
    return State6(
        horizontal=state_from_enu_flu(position_xyz, orientation_xyzw, linear_xyz, angular_xyz),
        down_m=-position_xyz[2],
        phi_rad=math.atan2(ned[2][1], ned[2][2]),
        theta_rad=-math.asin(max(-1.0, min(1.0, ned[2][0]))),
        w_mps=-linear_xyz[2],
        p_radps=angular_xyz[0],
        q_radps=-angular_xyz[1],
    )


def state6_from_ned_frd(position_xyz, orientation_xyzw, linear_xyz, angular_xyz) -> State6:
    """Odometry already in NED/FRD, all six degrees of freedom."""
    r = _rotation(*orientation_xyzw)
    return State6(
        horizontal=state_from_ned_frd(position_xyz, orientation_xyzw, linear_xyz, angular_xyz),
        down_m=position_xyz[2],
        phi_rad=math.atan2(r[2][1], r[2][2]),
        theta_rad=-math.asin(max(-1.0, min(1.0, r[2][0]))),
        w_mps=linear_xyz[2],
        p_radps=angular_xyz[0],
        q_radps=angular_xyz[1],
    )


def body_vector_frd(xyz, published_ned: bool = False):
    """A body- or sensor-frame vector as published (FLU by default, FRD with `frames: ned`) in FRD."""
    x, y, z = xyz
    return (x, y, z) if published_ned else (x, -y, -z)


def world_vector_ned(xyz, published_ned: bool = False):
    """A world-frame vector as published (ENU by default, NED with `frames: ned`) in NED."""
    x, y, z = xyz
    return (x, y, z) if published_ned else (y, x, -z)
