#!/usr/bin/env python3
"""Reference data from Fossen's Python Vehicle Simulator (PVS), run unmodified.

Usage: python3 pvs_make_references.py /path/to/PythonVehicleSimulator/src [out_dir]

This script only drives PVS's own classes and functions (`remus100`, `torpedo`, `semisub`,
`gnc.forceLiftDrag`, `gnc.attitudeEuler`) and writes what they return; none of PVS's code is
copied here. The commit used is in PVS_COMMIT and in every file written. Needs numpy.
"""
import json
import math
import sys
from pathlib import Path

import numpy as np

PVS_COMMIT = "c717e073d7a839dcb5956cf20c595132f1fa249a"
H_REF = 0.005          # PVS forward-Euler step for the trajectories, s
T_END = 120.0          # trajectory length, s
EVERY = 0.5            # recording interval, s
DEG = math.pi / 180.0

sys.path.insert(0, sys.argv[1])
OUT = Path(sys.argv[2] if len(sys.argv) > 2 else Path(__file__).parent)

from python_vehicle_simulator.lib.gnc import attitudeEuler, forceLiftDrag  # noqa: E402
from python_vehicle_simulator.lib.models import clarke83  # noqa: E402
from python_vehicle_simulator.vehicles.shipClarke83 import shipClarke83  # noqa: E402
from python_vehicle_simulator.vehicles.remus100 import remus100  # noqa: E402
from python_vehicle_simulator.vehicles.semisub import semisub  # noqa: E402
from python_vehicle_simulator.vehicles.torpedo import torpedo  # noqa: E402


def rows(m):
    return [[float(x) for x in r] for r in np.asarray(m)]


def make(kind, v_c=0.0, beta_c_deg=0.0):
    cls = {"remus100": remus100, "torpedo": torpedo, "semisub": semisub}[kind]
    return cls("stepInput", 0, 0, 0, v_c, beta_c_deg)


def set_actuators(vehicle, kind, u_actual):
    """torpedo keeps its actuator states inside the vehicle (dynamics ignores u_actual)."""
    if kind == "torpedo":
        for a, x in zip(vehicle.actuators, u_actual):
            if hasattr(a, "u_actual_fin"):
                a.u_actual_fin = float(x)
            else:
                a.u_actual_n = float(x)


def one_step(kind, eta, nu, u_actual, v_c=0.0, beta_c_deg=0.0):
    """nu_dot = (nu[k+1] - nu[k]) / h from one PVS dynamics() call with h = 1 s."""
    vehicle = make(kind, v_c, beta_c_deg)
    set_actuators(vehicle, kind, u_actual)
    nu0 = np.array(nu, float)
    nu1, _ = vehicle.dynamics(np.array(eta, float), nu0.copy(), np.array(u_actual, float),
                              np.array(u_actual, float), 1.0)
    return {"eta": list(map(float, eta)), "nu": list(map(float, nu)),
            "u_actual": list(map(float, u_actual)), "V_c": v_c, "beta_c_deg": beta_c_deg,
            "nu_dot": [float(x) for x in (np.asarray(nu1) - nu0)]}


def trajectory(kind, u_control, v_c=0.0, beta_c_deg=0.0):
    """The PVS main-loop order: dynamics() steps nu and the actuators by forward Euler,
    then attitudeEuler() steps eta with the new nu."""
    vehicle = make(kind, v_c, beta_c_deg)
    eta = np.zeros(6)
    nu = np.zeros(6)
    u_actual = np.zeros(len(u_control))
    n = int(round(T_END / H_REF))
    every = int(round(EVERY / H_REF))
    out = [[0.0] + list(eta) + list(nu) + list(u_actual)]
    for k in range(1, n + 1):
        nu, u_actual = vehicle.dynamics(eta, nu.copy(), u_actual.copy(),
                                        np.array(u_control, float), H_REF)
        eta = attitudeEuler(eta, nu, H_REF)
        if kind == "torpedo":
            u_actual = np.array([a.u_actual_fin if hasattr(a, "u_actual_fin")
                                 else a.u_actual_n for a in vehicle.actuators])
        if k % every == 0:
            out.append([k * H_REF] + list(eta) + list(nu) + list(u_actual))
    return out


def write_csv(name, header, data, comment):
    path = OUT / name
    with open(path, "w") as f:
        f.write(f"# {comment}\n")
        f.write(",".join(header) + "\n")
        for r in data:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    print("wrote", path)


STATE = ["t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
AUV_CASES = {
    # name: (rudder rad, stern planes rad, rpm, V_c m/s, beta_c deg)
    "straight": (0.0, 0.0, 1525.0, 0.0, 0.0),
    "turn": (5 * DEG, 0.0, 1525.0, 0.0, 0.0),
    "dive": (0.0, 5 * DEG, 1525.0, 0.0, 0.0),
    "straight_current": (0.0, 0.0, 1525.0, 0.5, 135.0),
    "turn_current": (5 * DEG, 0.0, 1525.0, 0.5, 90.0),
}


def auv_controls(kind, rudder, planes, rpm):
    if kind == "remus100":
        return [rudder, planes, rpm]
    # torpedo: [top rudder, bottom rudder, starboard stern plane, port stern plane, rpm],
    # paired as PVS's stepInput pairs them: rudders [+d, -d], stern planes [-ds, +ds].
    return [rudder, -rudder, -planes, planes, rpm]


def auv(kind):
    v = make(kind)
    ref = {"source": f"PythonVehicleSimulator {kind}() commit {PVS_COMMIT}, run unmodified "
                     "(tests/data/pvs_make_references.py)",
           "M_RB": rows(v.MRB), "M_A": rows(v.MA), "M": rows(v.M), "M_inv": rows(v.Minv),
           "W": float(v.W), "B": float(v.B), "r_bg": list(map(float, v.r_bg)),
           "CD_0": float(v.CD_0), "S": float(v.S), "L": float(v.L), "diam": float(v.diam)}
    n_act = 3 if kind == "remus100" else 5
    def act(rudder, planes, rpm):
        return auv_controls(kind, rudder, planes, rpm)
    ref["one_step"] = [
        one_step(kind, [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], act(0, 0, 1525)),
        one_step(kind, [1, 2, 3, 0.05, -0.1, 0.4], [2.0, 0.1, -0.05, 0.02, 0.03, -0.04],
                 act(0.1, -0.05, 1200)),
        one_step(kind, [0, 0, 10, -0.2, 0.3, 2.0], [1.2, -0.3, 0.4, -0.1, 0.05, 0.2],
                 act(-0.2, 0.2, 800)),
        one_step(kind, [0, 0, 5, 0.1, -0.2, -1.0], [-0.5, 0.05, 0.1, 0.0, -0.02, 0.03],
                 act(0.05, 0.1, -600)),
        one_step(kind, [0, 0, 2, 0.0, 0.0, 0.7], [1.8, 0.2, -0.1, 0.0, 0.0, 0.05],
                 act(0.08, 0.02, 1400), 0.5, 135.0),
        one_step(kind, [0, 0, 2, 0.0, 0.0, -0.3], [0.3, -0.1, 0.2, 0.0, 0.0, -0.1],
                 act(-0.1, 0.05, 300), 0.8, -60.0),
    ]
    if kind == "torpedo":
        # Both rudders and both stern planes the same way: the fins' roll couple.
        ref["one_step"].append(one_step(kind, [0, 0, 3, 0.05, 0.1, 0.2],
                                        [1.5, 0.1, 0.1, 0.05, -0.03, 0.02],
                                        [0.1, 0.1, 0.06, 0.06, 1000]))
    assert all(len(s["u_actual"]) == n_act for s in ref["one_step"])
    if kind == "remus100":
        ref["force_lift_drag"] = [
            {"alpha": a, "U_r": u, "tau": [float(x) for x in forceLiftDrag(v.diam, v.S, v.CD_0, a, u)]}
            for a, u in [(0.0, 2.5), (0.1, 2.0), (-0.35, 1.5), (0.8, 0.7), (3.0, 0.4), (-2.5, 1.1)]
        ]
    path = OUT / f"{kind}_pvs.json"
    path.write_text(json.dumps(ref, indent=1) + "\n")
    print("wrote", path)
    names = (["delta_r", "delta_s", "n_rpm"] if kind == "remus100" else
             ["delta_top", "delta_bottom", "delta_star", "delta_port", "n_rpm"])
    for case, (rudder, planes, rpm, v_c, beta_c) in AUV_CASES.items():
        u = act(rudder, planes, rpm)
        data = trajectory(kind, u, v_c, beta_c)
        write_csv(f"traj_{kind}_{case}_pvs.csv", STATE + names, data,
                  f"PVS {kind}() commit {PVS_COMMIT}; forward Euler h = {H_REF} s in the "
                  f"mainLoop order; from rest; u_control = {u} (fins rad, propeller rpm) held; "
                  f"V_c = {v_c} m/s, beta_c = {beta_c} deg")


def semisub_refs():
    v = make("semisub")
    ref = {"source": f"PythonVehicleSimulator semisub() commit {PVS_COMMIT}, run unmodified "
                     "(tests/data/pvs_make_references.py)",
           "M": rows(v.M), "M_inv": rows(v.Minv), "D": rows(v.D), "G": rows(v.G),
           "B": rows(v.B), "n_max": list(map(float, v.n_max)), "L": float(v.L)}
    ref["one_step"] = [
        one_step("semisub", [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [100, -80, 60, 150, 200, 250]),
        one_step("semisub", [10, -5, 0.5, 0.02, -0.01, 0.3], [0.5, -0.2, 0.05, 0.01, -0.02, 0.01],
                 [-160, 160, 30, -45, -100, 220]),
        one_step("semisub", [0, 0, 0.2, 0.0, 0.0, 0.4], [0.3, 0.1, 0.0, 0.0, 0.0, 0.0],
                 [0, 0, 0, 0, 150, 150], 0.5, 45.0),
    ]
    (OUT / "semisub_pvs.json").write_text(json.dumps(ref, indent=1) + "\n")
    print("wrote", OUT / "semisub_pvs.json")
    names = [f"n{i}_rpm" for i in range(1, 7)]
    cases = {
        "ahead": ([0, 0, 0, 0, 200, 200], 0.0, 0.0),
        "turn": ([100, 100, -100, -100, 150, 250], 0.0, 0.0),
        "ahead_current": ([0, 0, 0, 0, 200, 200], 0.5, 45.0),
    }
    for case, (u, v_c, beta_c) in cases.items():
        data = trajectory("semisub", u, v_c, beta_c)
        write_csv(f"traj_semisub_{case}_pvs.csv", STATE + names, data,
                  f"PVS semisub() commit {PVS_COMMIT}; forward Euler h = {H_REF} s in the "
                  f"mainLoop order; from rest; u_control = {u} rpm held; V_c = {v_c} m/s, "
                  f"beta_c = {beta_c} deg")


def clarke83_refs():
    """clarke83(U, L, B, T, Cb, R66, xg = 0, T_surge = L) as shipClarke83 calls it, for two
    ships; clarke83 adds 0.001 to U, so it is called with U - 0.001. The rudder's load at
    U (u = U, the rest 0) and delta = 0.1 rad: M (nu_dot(delta) - nu_dot(0)) from two
    shipClarke83.dynamics() calls with h = 1 s."""
    out = {"source": f"PythonVehicleSimulator lib/models.py clarke83 and vehicles/shipClarke83.py "
                     f"commit {PVS_COMMIT}, run unmodified (tests/data/pvs_make_references.py)",
           "ships": []}
    for (L, B, T, Cb, U) in [(50.0, 7.0, 5.0, 0.7, 3.0), (120.0, 18.0, 7.0, 0.8, 6.0)]:
        R66 = 0.27 * L if L > 100 else 0.25 * L
        M, N = clarke83(U - 0.001, L, B, T, Cb, R66, 0, L)
        ship = shipClarke83("stepInput", 0, L, B, T, Cb, 0, 0, 1e5)
        nu = np.array([U, 0, 0, 0, 0, 0], float)
        d = []
        for delta in (0.1, 0.0):
            n1, _ = ship.dynamics(np.zeros(6), nu.copy(), np.array([delta]), np.array([delta]), 1.0)
            d.append(np.asarray(n1) - nu)
        M_ur, _ = clarke83(U, L, B, T, Cb, R66, 0, L)
        dnu = (d[0] - d[1])[[0, 1, 5]]
        out["ships"].append({"L": L, "B": B, "T": T, "Cb": Cb, "U": U, "R66": R66,
                             "M": rows(M), "N": rows(N),
                             "rudder_delta_rad": 0.1,
                             "tau_rudder_XYN": [float(x) for x in M_ur @ dnu]})
    (OUT / "clarke83_pvs.json").write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", OUT / "clarke83_pvs.json")


if __name__ == "__main__":
    which = sys.argv[3:] or ["remus100", "torpedo", "semisub", "clarke83"]
    for kind in which:
        {"semisub": semisub_refs, "clarke83": clarke83_refs}.get(kind, lambda: auv(kind))()
