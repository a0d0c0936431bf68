#!/usr/bin/env python3
"""Plot a run: a rosbag2 (MCAP or sqlite3) or a `vessel-sim batch` CSV -> PNG figures.

    python3 tools/plot.py run_bag --out plots --heading-setpoint-deg 45 --speed-setpoint-mps 1.5
    python3 tools/plot.py run.csv --out plots --position-setpoint 0 0

Figures (in NED/FRD, as a marine engineer reads them: North up, East right, heading
clockwise from North, whatever frames the simulator published in):
  track.png            North-East track, start, end and the position setpoint
  heading_speed.png    heading and speed against their setpoints, heading error
  environment.png      each environment wrench (wind, waves, drift, current): X, Y, N
  thrusters.png        thruster commands (per-thruster topics or the array), cmd_wrench, and
                       fin deflections (CSV) or commands (fins/<name>/cmd) when the craft has fins;
                       a panel with nothing to show says so (`vessel-sim run --record` bags hold
                       the commands the node received; `batch --out x.mcap` bags hold none)
Bags are read with `rosbags` (any ROS 2 distro's type store; default Jazzy). Odometry in ENU/FLU
(REP 103, the default) is turned into NED/FRD; frame ids ending in `_ned`/`_frd` are taken as is.
Messages without a header (thruster commands, cmd_wrench) are put on the simulation time axis
through the /clock messages recorded before them.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

LOADS = ("wind", "waves", "drift", "current")
WRENCHES = LOADS + ("thrust",)  # wrench/thrust: what the thrusters and tau delivered


# ---------------------------------------------------------------- loading

def load(path: Path, namespace: str | None = None, distro: str = "jazzy", thruster_names=()) -> dict[str, np.ndarray]:
    """A run as columns named like the batch CSV (t, N, E, psi, u, v, r, <load>_X ... ).
    `thruster_names` name the elements of a `thrusters/cmd` array (vessel file order)."""
    path = Path(path)
    if path.suffix == ".csv":
        return load_csv(path)
    if path.suffix == ".npy":
        raw = np.load(path)  # the batch table as a structured array, named as the CSV
        return {name: np.atleast_1d(raw[name]) for name in raw.dtype.names}
    run = load_bag(path, namespace, distro)
    for i, name in enumerate(thruster_names):
        if f"cmd_{i}" in run:
            run[f"cmd_{name}"], run[f"cmd_{name}_t"] = run.pop(f"cmd_{i}"), run.pop(f"cmd_{i}_t")
    return run


def load_csv(path: Path) -> dict[str, np.ndarray]:
    raw = np.genfromtxt(path, delimiter=",", names=True, deletechars="", dtype=float)
    return {name: np.atleast_1d(raw[name]) for name in raw.dtype.names}


def _yaw(q) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _stamp_s(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def load_bag(path: Path, namespace: str | None = None, distro: str = "jazzy") -> dict[str, np.ndarray]:
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore({"jazzy": Stores.ROS2_JAZZY, "humble": Stores.ROS2_HUMBLE}[distro])
    ns = "" if not namespace else "/" + namespace.strip("/")
    odom, loads, clock, cmds, arrays, wrench_cmd = [], {w: [] for w in WRENCHES}, [], {}, [], []
    fin_cmds = {}
    with Reader(path) as reader:
        for conn, bag_ns, raw in reader.messages():
            topic = conn.topic
            if ns and not (topic.startswith(ns + "/") or topic == "/clock"):
                continue
            rel = topic[len(ns):].lstrip("/") if ns else topic.lstrip("/")
            if conn.msgtype == "rosgraph_msgs/msg/Clock":
                m = store.deserialize_cdr(raw, conn.msgtype)
                clock.append((bag_ns, m.clock.sec + 1e-9 * m.clock.nanosec))
            elif conn.msgtype == "nav_msgs/msg/Odometry" and rel.split("/")[-1] == "odom":
                m = store.deserialize_cdr(raw, conn.msgtype)
                odom.append(_odom_row(m))
            elif conn.msgtype == "geometry_msgs/msg/WrenchStamped" and rel.split("/")[-1] in WRENCHES and "wrench" in rel:
                m = store.deserialize_cdr(raw, conn.msgtype)
                loads[rel.split("/")[-1]].append(_wrench_row(_stamp_s(m.header), m.wrench, m.header.frame_id))
            elif conn.msgtype == "std_msgs/msg/Float64" and rel.startswith("thrusters/") and rel.endswith("/cmd"):
                m = store.deserialize_cdr(raw, conn.msgtype)
                cmds.setdefault(rel.split("/")[1], []).append((bag_ns, m.data))
            elif conn.msgtype == "std_msgs/msg/Float64" and rel.startswith("fins/") and rel.endswith("/cmd"):
                m = store.deserialize_cdr(raw, conn.msgtype)
                fin_cmds.setdefault(rel.split("/")[1], []).append((bag_ns, m.data))
            elif conn.msgtype == "std_msgs/msg/Float64MultiArray" and rel == "thrusters/cmd":
                m = store.deserialize_cdr(raw, conn.msgtype)
                arrays.append((bag_ns, np.asarray(m.data, dtype=float)))
            elif conn.msgtype in ("geometry_msgs/msg/Wrench", "geometry_msgs/msg/WrenchStamped") and rel.startswith("cmd_wrench"):
                m = store.deserialize_cdr(raw, conn.msgtype)
                w = m.wrench if hasattr(m, "wrench") else m
                wrench_cmd.append((bag_ns, w.force.x, w.force.y, w.torque.z))
    if not odom:
        raise ValueError(f"{path}: no nav_msgs/msg/Odometry topic named odom{' under ' + ns if ns else ''}")
    odom.sort()
    cols = dict(zip(("t", "N", "E", "psi", "u", "v", "r"), np.array(odom).T))
    for load_name, rows in loads.items():
        if rows:
            rows.sort()
            arr = np.array(rows).T
            cols[f"{load_name}_t"] = arr[0]
            for i, d in enumerate(("X", "Y", "N")):
                cols[f"{load_name}_{d}"] = arr[i + 1]
    to_sim = _bag_to_sim_time(clock)
    for name, rows in sorted(cmds.items()):
        t, v = np.array(rows).T
        cols[f"cmd_{name}_t"], cols[f"cmd_{name}"] = to_sim(t), v
    for name, rows in sorted(fin_cmds.items()):
        t, v = np.array(rows).T
        cols[f"fincmd_{name}_t"], cols[f"fincmd_{name}"] = to_sim(t), v
    if arrays:
        width = max(len(a) for _, a in arrays)
        t = to_sim(np.array([b for b, _ in arrays], dtype=float))
        for i in range(width):
            cols[f"cmd_{i}_t"] = t
            cols[f"cmd_{i}"] = np.array([a[i] if i < len(a) else np.nan for _, a in arrays])
    if wrench_cmd:
        arr = np.array(wrench_cmd, dtype=float).T
        cols["cmd_wrench_t"] = to_sim(arr[0])
        cols["cmd_wrench_X"], cols["cmd_wrench_Y"], cols["cmd_wrench_N"] = arr[1], arr[2], arr[3]
    return cols


def _odom_row(m):
    p, q = m.pose.pose.position, m.pose.pose.orientation
    lin, ang = m.twist.twist.linear, m.twist.twist.angular
    if m.header.frame_id.endswith("_ned"):
        return (_stamp_s(m.header), p.x, p.y, _yaw(q), lin.x, lin.y, ang.z)
    # ENU/FLU -> NED/FRD: N = y, E = x, psi = pi/2 - yaw_enu; v = -y, r = -z.
    psi = (0.5 * math.pi - _yaw(q) + math.pi) % (2 * math.pi) - math.pi
    return (_stamp_s(m.header), p.y, p.x, psi, lin.x, -lin.y, -ang.z)


def _wrench_row(t, w, frame_id):
    if frame_id.endswith("_frd"):
        return (t, w.force.x, w.force.y, w.torque.z)
    return (t, w.force.x, -w.force.y, -w.torque.z)


def _bag_to_sim_time(clock):
    """Bag receive time -> the newest /clock received before it (first clock before that)."""
    if not clock:
        return lambda t: np.asarray(t, dtype=float) * 1e-9
    clock.sort()
    bag_ns = np.array([c[0] for c in clock], dtype=float)
    sim = np.array([c[1] for c in clock])

    def convert(t):
        idx = np.searchsorted(bag_ns, np.asarray(t, dtype=float), side="right") - 1
        return sim[np.clip(idx, 0, len(sim) - 1)]

    return convert


# ---------------------------------------------------------------- plotting

def _gapped(t, y):
    """Break the line where samples are missing (a gap of more than 3 typical steps)."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    if t.size < 3:
        return t, y
    dt = np.diff(t)
    gaps = np.nonzero(dt > 3.0 * np.median(dt))[0]
    if gaps.size == 0:
        return t, y
    return np.insert(t, gaps + 1, np.nan), np.insert(y, gaps + 1, np.nan)


def make_figures(run: dict[str, np.ndarray], heading_setpoint_deg=None, speed_setpoint_mps=None,
                 position_setpoint=None, title: str = "") -> dict[str, "object"]:
    """Matplotlib figures by file name; nothing is written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figs = {}
    t = run["t"]
    # Track: East on the horizontal axis, North up, equal scales.
    fig, ax = plt.subplots(figsize=(6.4, 6.0))
    ax.plot(run["E"], run["N"], lw=1.2, label="track")
    ax.plot(run["E"][0], run["N"][0], "go", label="start")
    ax.plot(run["E"][-1], run["N"][-1], "rs", label="end")
    if position_setpoint is not None:
        n_d, e_d = position_setpoint
        ax.plot(e_d, n_d, "k+", ms=14, mew=2, label="setpoint")
        r = np.hypot(run["N"] - n_d, run["E"] - e_d)
        ax.set_title(f"{title} track (max {r.max():.2f} m from setpoint)".strip())
    else:
        ax.set_title(f"{title} track".strip())
    ax.set_xlabel("East (m)")
    ax.set_ylabel("North (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.4)
    ax.legend(loc="best")
    figs["track.png"] = fig

    rows = 3 if heading_setpoint_deg is not None else 2
    fig, axes = plt.subplots(rows, 1, figsize=(8.0, 2.6 * rows), sharex=True)
    heading = np.degrees(np.unwrap(run["psi"]))
    axes[0].plot(t, heading, lw=1.0, label="heading psi")
    if heading_setpoint_deg is not None:
        # The setpoint drawn on the turn of the unwrapped heading it is reached on.
        shift = 360.0 * np.round((heading[-1] - heading_setpoint_deg) / 360.0)
        axes[0].axhline(heading_setpoint_deg + shift, color="k", ls="--", lw=1.0, label="setpoint")
        err = (np.degrees(run["psi"]) - heading_setpoint_deg + 180.0) % 360.0 - 180.0
        axes[2].plot(t, err, lw=1.0, color="tab:red")
        axes[2].set_ylabel("heading error (deg)")
        axes[2].grid(True, alpha=0.4)
    axes[0].set_ylabel("heading (deg, from North)")
    axes[0].legend(loc="best")
    axes[0].grid(True, alpha=0.4)
    axes[1].plot(t, run["u"], lw=1.0, label="surge u")
    axes[1].plot(t, np.hypot(run["u"], run["v"]), lw=0.8, alpha=0.7, label="speed |(u, v)|")
    if speed_setpoint_mps is not None:
        axes[1].axhline(speed_setpoint_mps, color="k", ls="--", lw=1.0, label="setpoint")
    axes[1].set_ylabel("speed (m/s)")
    axes[1].legend(loc="best")
    axes[1].grid(True, alpha=0.4)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"{title} heading and speed".strip())
    figs["heading_speed.png"] = fig

    # First-order wave loads are an order of magnitude above the slow ones: own column.
    fig, axes = plt.subplots(3, 2, figsize=(11.0, 7.5), sharex=True)
    for load_name in LOADS:
        if f"{load_name}_X" not in run:
            continue
        tl = run.get(f"{load_name}_t", t)
        col = 0 if load_name == "waves" else 1
        for row, dof in enumerate(("X", "Y", "N")):
            axes[row, col].plot(*_gapped(tl, run[f"{load_name}_{dof}"]), lw=0.9, label=load_name)
    for row, label in enumerate(("X surge (N)", "Y sway (N)", "N yaw (N m)")):
        for col in (0, 1):
            axes[row, col].grid(True, alpha=0.4)
        axes[row, 0].set_ylabel(label)
    axes[0, 0].set_title("first-order waves")
    axes[0, 1].set_title("wind, wave drift, current")
    for col in (0, 1):
        if axes[0, col].lines:
            axes[0, col].legend(loc="best", ncol=3)
        axes[-1, col].set_xlabel("time (s)")
    fig.suptitle(f"{title} environment loads, body frame FRD".strip())
    figs["environment.png"] = fig

    # Fins (control surfaces): deflections from a CSV, commands from a bag.
    fin_defl = sorted(k[: -len("_deflection")] for k in run if k.endswith("_deflection"))
    fin_cmd = sorted(k[len("fincmd_"):-2] for k in run if k.startswith("fincmd_") and k.endswith("_t"))
    fins = bool(fin_defl or fin_cmd)
    fig, axes = plt.subplots(3 if fins else 2, 1, figsize=(8.0, 7.5 if fins else 5.5), sharex=True)
    if fins:
        for name in fin_cmd:
            axes[2].plot(*_gapped(run[f"fincmd_{name}_t"], np.degrees(run[f"fincmd_{name}"])), lw=0.9,
                         label=f"{name} command")
        for name in fin_defl:
            axes[2].plot(t, np.degrees(run[f"{name}_deflection"]), lw=0.9, label=f"{name} deflection")
        axes[2].set_ylabel("fin (deg)")
        axes[2].legend(loc="best")
    cmd_names = sorted(k[4:-2] for k in run if k.startswith("cmd_") and k.endswith("_t") and k != "cmd_wrench_t")
    csv_names = sorted(k[: -len("_speed")] for k in run if k.endswith("_speed"))
    for name in cmd_names:
        axes[0].plot(*_gapped(run[f"cmd_{name}_t"], run[f"cmd_{name}"]), lw=0.9, label=f"{name} command")
    for name in csv_names:
        axes[0].plot(t, run[f"{name}_speed"], lw=0.9, label=f"{name} shaft speed")
    axes[0].set_ylabel("thruster (rad/s)")
    if cmd_names or csv_names:
        axes[0].legend(loc="best")
    else:
        # Say so rather than leave the panel blank: a bag of what the node publishes alone
        # (`vessel-sim batch --out x.mcap`, a recorder that missed the controller) has none.
        axes[0].text(0.5, 0.5, "no thruster commands in this recording", transform=axes[0].transAxes,
                     ha="center", va="center", color="0.4")
    if "cmd_wrench_t" in run:
        tw = run["cmd_wrench_t"]
        axes[1].plot(*_gapped(tw, run["cmd_wrench_X"]), lw=0.9, label="cmd X (N)")
        axes[1].plot(*_gapped(tw, run["cmd_wrench_Y"]), lw=0.9, label="cmd Y (N)")
        axes[1].plot(*_gapped(tw, run["cmd_wrench_N"] / 10.0), lw=0.9, label="cmd N / 10 (N m)")
    if "thrust_X" in run:
        tt = run.get("thrust_t", t)
        for dof, scale, color in (("X", 1.0, "tab:blue"), ("Y", 1.0, "tab:orange"), ("N", 0.1, "tab:green")):
            unit = "N" if dof != "N" else "N m"
            name = f"delivered {dof}" + (" / 10" if scale != 1.0 else "") + f" ({unit})"
            axes[1].plot(*_gapped(tt, run[f"thrust_{dof}"] * scale), lw=0.8, ls="--", color=color, label=name)
    if axes[1].lines:
        axes[1].legend(loc="best", ncol=2, fontsize="small")
    else:
        axes[1].text(0.5, 0.5, "no wrench commands or delivered thrust in this recording",
                     transform=axes[1].transAxes, ha="center", va="center", color="0.4")
    axes[1].set_ylabel("tau, body FRD")
    for ax in axes:
        ax.grid(True, alpha=0.4)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"{title} thruster{', fin' if fins else ''} and wrench commands".strip())
    figs["thrusters.png"] = fig
    return figs


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", type=Path, help="rosbag2 directory or .mcap file, or a batch CSV or .npy")
    ap.add_argument("--out", type=Path, default=Path("plots"), help="directory for the PNGs")
    ap.add_argument("--namespace", help="vessel namespace in the bag, e.g. otter")
    ap.add_argument("--distro", choices=("jazzy", "humble"), default="jazzy")
    ap.add_argument("--heading-setpoint-deg", type=float)
    ap.add_argument("--speed-setpoint-mps", type=float)
    ap.add_argument("--position-setpoint", type=float, nargs=2, metavar=("NORTH_M", "EAST_M"))
    ap.add_argument("--thruster-names", nargs="+", default=(), metavar="NAME",
                    help="names of the thrusters/cmd array elements, vessel file order")
    ap.add_argument("--title", default="")
    ap.add_argument("--dpi", type=int, default=110)
    args = ap.parse_args(argv)
    run = load(args.run, args.namespace, args.distro, args.thruster_names)
    figs = make_figures(run, args.heading_setpoint_deg, args.speed_setpoint_mps, args.position_setpoint, args.title)
    args.out.mkdir(parents=True, exist_ok=True)
    for name, fig in figs.items():
        fig.tight_layout()
        fig.savefig(args.out / name, dpi=args.dpi)
        print(args.out / name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
