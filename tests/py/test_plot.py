"""tools/plot.py on runs with known analytic curves: a steady turn on a circle, written as a
batch CSV and as rosbag2 bags (MCAP, sqlite3) in REP 103 frames, so that the NED/FRD
conversion, the time axis of unstamped commands and the figures can be checked exactly."""

import math

import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

import loop_support  # noqa: F401  (puts tools/ on sys.path)
import plot

R_M, W_RADPS, DT_S, STEPS = 20.0, 0.05, 0.1, 600  # a 20 m circle, 2 min, turning to starboard
WALL0_NS = 1_700_000_000_000_000_000  # bag receive times: wall clock, not sim time


def circle():
    t = np.arange(STEPS) * DT_S
    psi = (W_RADPS * t + math.pi) % (2 * math.pi) - math.pi
    return {
        "t": t,
        "N": R_M * np.sin(W_RADPS * t),
        "E": R_M * (1.0 - np.cos(W_RADPS * t)),
        "psi": psi,
        "u": np.full_like(t, R_M * W_RADPS),
        "v": np.full_like(t, 0.01),
        "r": np.full_like(t, W_RADPS),
        "wind": np.stack([np.cos(t), 2.0 * np.sin(t), np.full_like(t, 3.0)]),  # FRD X, Y, N
    }


def write_csv(path, c):
    cols = ["t", "N", "E", "D", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "left_speed", "right_speed"]
    cols += [f"wind_{d}" for d in "XYZKMN"]
    z = np.zeros_like(c["t"])
    data = [c["t"], c["N"], c["E"], z, z, z, c["psi"], c["u"], c["v"], z, z, z, c["r"], z + 60.0, z + 40.0]
    w = c["wind"]
    data += [w[0], w[1], z, z, z, w[2]]
    np.savetxt(path, np.stack(data, axis=1), delimiter=",", header=",".join(cols), comments="")


def write_bag(path, c, storage):
    store = get_typestore(Stores.ROS2_JAZZY)
    M = store.types
    Time, Header = M["builtin_interfaces/msg/Time"], M["std_msgs/msg/Header"]
    V3, Pt, Q = M["geometry_msgs/msg/Vector3"], M["geometry_msgs/msg/Point"], M["geometry_msgs/msg/Quaternion"]
    cov = np.zeros(36)
    with Writer(path, version=9, storage_plugin=storage) as w:
        clock = w.add_connection("/clock", "rosgraph_msgs/msg/Clock", typestore=store)
        odom = w.add_connection("/otter/odom", "nav_msgs/msg/Odometry", typestore=store)
        wind = w.add_connection("/otter/wrench/wind", "geometry_msgs/msg/WrenchStamped", typestore=store)
        left = w.add_connection("/otter/thrusters/left/cmd", "std_msgs/msg/Float64", typestore=store)
        arr = w.add_connection("/otter/thrusters/cmd", "std_msgs/msg/Float64MultiArray", typestore=store)
        Dim, Layout = M["std_msgs/msg/MultiArrayDimension"], M["std_msgs/msg/MultiArrayLayout"]
        for k, t in enumerate(c["t"]):
            stamp = Time(sec=int(t), nanosec=int(round((t - int(t)) * 1e9)))
            bag = WALL0_NS + k * 7_000_000  # 7 ms of wall time per tick
            w.write(clock, bag, store.serialize_cdr(M["rosgraph_msgs/msg/Clock"](clock=stamp), "rosgraph_msgs/msg/Clock"))
            yaw = 0.5 * math.pi - c["psi"][k]  # ENU yaw
            msg = M["nav_msgs/msg/Odometry"](
                header=Header(stamp=stamp, frame_id="world"),
                child_frame_id="otter/base_link",
                pose=M["geometry_msgs/msg/PoseWithCovariance"](
                    pose=M["geometry_msgs/msg/Pose"](
                        position=Pt(x=c["E"][k], y=c["N"][k], z=0.0),
                        orientation=Q(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)),
                    ),
                    covariance=cov,
                ),
                twist=M["geometry_msgs/msg/TwistWithCovariance"](
                    twist=M["geometry_msgs/msg/Twist"](
                        linear=V3(x=c["u"][k], y=-c["v"][k], z=0.0), angular=V3(x=0.0, y=0.0, z=-c["r"][k])
                    ),
                    covariance=cov,
                ),
            )
            w.write(odom, bag + 1000, store.serialize_cdr(msg, "nav_msgs/msg/Odometry"))
            fx, fy, mz = c["wind"][:, k]
            ws = M["geometry_msgs/msg/WrenchStamped"](
                header=Header(stamp=stamp, frame_id="otter/base_link"),
                wrench=M["geometry_msgs/msg/Wrench"](force=V3(x=fx, y=-fy, z=0.0), torque=V3(x=0.0, y=0.0, z=-mz)),
            )
            w.write(wind, bag + 2000, store.serialize_cdr(ws, "geometry_msgs/msg/WrenchStamped"))
            # The controller answers tick k a little later (still before tick k+1's /clock).
            w.write(left, bag + 3_000_000, store.serialize_cdr(M["std_msgs/msg/Float64"](data=float(k)), "std_msgs/msg/Float64"))
            a = M["std_msgs/msg/Float64MultiArray"](
                layout=Layout(dim=[Dim(label=f"stamp={stamp.sec}.{stamp.nanosec:09d}", size=2, stride=2)], data_offset=0),
                data=np.array([2.0 * k, -1.0 * k]),
            )
            w.write(arr, bag + 3_500_000, store.serialize_cdr(a, "std_msgs/msg/Float64MultiArray"))


@pytest.mark.parametrize("storage", [StoragePlugin.MCAP, StoragePlugin.SQLITE3])
def test_bag_is_read_back_in_ned_frd_on_the_sim_clock(tmp_path, storage):
    c = circle()
    write_bag(tmp_path / "bag", c, storage)
    run = plot.load(tmp_path / "bag", namespace="otter", thruster_names=("port", "starboard"))
    for key in ("t", "N", "E", "u", "v", "r"):
        assert run[key] == pytest.approx(c[key], abs=1e-9), key
    assert np.abs((run["psi"] - c["psi"] + math.pi) % (2 * math.pi) - math.pi).max() < 1e-9
    assert run["wind_Y"] == pytest.approx(c["wind"][1], abs=1e-9)
    assert run["wind_N"] == pytest.approx(c["wind"][2], abs=1e-9)
    # Command k was received after tick k's /clock: it belongs to t_k.
    assert run["cmd_left"] == pytest.approx(np.arange(STEPS))
    assert run["cmd_left_t"] == pytest.approx(c["t"], abs=1e-9)
    # The thruster array's elements take the names given, in order.
    assert run["cmd_port"] == pytest.approx(2.0 * np.arange(STEPS))
    assert run["cmd_starboard"] == pytest.approx(-np.arange(STEPS))
    assert run["cmd_port_t"] == pytest.approx(c["t"], abs=1e-9)


def test_csv_figures_put_north_up_and_the_setpoints_where_asked(tmp_path):
    c = circle()
    write_csv(tmp_path / "run.csv", c)
    run = plot.load(tmp_path / "run.csv")
    figs = plot.make_figures(run, heading_setpoint_deg=90.0, speed_setpoint_mps=1.0, position_setpoint=(0.0, 0.0))
    track = figs["track.png"].axes[0].lines[0]
    assert track.get_xdata() == pytest.approx(c["E"]) and track.get_ydata() == pytest.approx(c["N"])
    hs = figs["heading_speed.png"].axes
    heading = hs[0].lines[0].get_ydata()
    # The unwrapped heading of a steady turn is a straight line of slope r.
    assert np.polyfit(c["t"], heading, 1)[0] == pytest.approx(math.degrees(W_RADPS), rel=1e-9)
    err = hs[2].lines[0].get_ydata()
    assert np.abs(err).max() <= 180.0 and err[0] == pytest.approx(-90.0)
    assert hs[1].lines[-1].get_ydata()[0] == 1.0  # the speed setpoint line
    env = figs["environment.png"].axes  # 3 x 2, row-major: waves left, slow loads right
    assert env[3].lines[0].get_ydata() == pytest.approx(c["wind"][1])
    assert len(figs["thrusters.png"].axes[0].lines) == 2  # left and right shaft speed


@pytest.mark.parametrize("kind", ["csv", "mcap"])
def test_main_writes_png_files(tmp_path, kind):
    c = circle()
    if kind == "csv":
        src = tmp_path / "run.csv"
        write_csv(src, c)
    else:
        src = tmp_path / "bag"
        write_bag(src, c, StoragePlugin.MCAP)
    out = tmp_path / "plots"
    assert plot.main([str(src), "--out", str(out), "--heading-setpoint-deg", "45", "--dpi", "40"]) == 0
    for name in ("track.png", "heading_speed.png", "environment.png", "thrusters.png"):
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000, name


def test_missing_samples_break_the_line_instead_of_bridging_it():
    t = np.array([0.0, 0.1, 0.2, 0.3, 5.0, 5.1, 5.2])
    tg, yg = plot._gapped(t, t * 2.0)
    assert np.isnan(tg[4]) and np.isnan(yg[4]) and tg.size == t.size + 1
    assert plot._gapped(t[:4], t[:4])[0].size == 4


def test_a_bag_without_odometry_is_refused_with_its_name(tmp_path):
    store = get_typestore(Stores.ROS2_JAZZY)
    with Writer(tmp_path / "empty", version=9, storage_plugin=StoragePlugin.MCAP) as w:
        w.add_connection("/clock", "rosgraph_msgs/msg/Clock", typestore=store)
    with pytest.raises(ValueError, match="empty.*Odometry"):
        plot.load(tmp_path / "empty")


def test_fin_deflections_of_a_batch_run_are_plotted(tmp_path):
    """The REMUS 100 transit (rudder +10 deg from 30 to 50 s) as `vessel-sim batch` writes
    it: the thrusters figure gains a fin panel with each fin's deflection in degrees."""
    import subprocess

    from conftest import REPO, sim_binary

    csv = tmp_path / "remus.csv"
    with open(csv, "w") as f:
        subprocess.run([str(sim_binary()), "batch", str(REPO / "config/scenarios/remus100_transit.yaml"),
                        "--duration", "60", "--every", "10"], stdout=f, check=True)
    run = plot.load(csv)
    figs = plot.make_figures(run)
    axes = figs["thrusters.png"].axes
    assert len(axes) == 3 and axes[2].get_ylabel() == "fin (deg)"
    lines = {ln.get_label(): ln for ln in axes[2].lines}
    assert set(lines) == {"rudder deflection", "stern_planes deflection"}
    t, rudder = lines["rudder deflection"].get_xdata(), lines["rudder deflection"].get_ydata()
    assert rudder[(t > 40) & (t < 50)] == pytest.approx(10.0, abs=1e-6)
    assert np.abs(rudder[t < 30]).max() == 0.0
