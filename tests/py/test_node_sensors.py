"""Sensors over DDS, read by an independent peer (cyclonedds): each sensor's topic, type,
frame id and stamps, its mounting on /tf_static, its latency as stamp against the tick it
arrives with (lockstep, so delivery is pinned to a tick), an IMU at a lever arm against a
reconstruction from the published odometry and acceleration, the same seed giving
identical sensor streams, `~/reset` restarting every sensor's stream from the seed, and the
`ned_frd` convention publishing the same measurements in NED/FRD axes and `_frd` frames."""
import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np
from cyclonedds.idl import IdlStruct
import cyclonedds.idl.types as t

import ros_types as rt
from conftest import COLLECT_QOS, TF_STATIC_QOS, Peer, scenario_yaml, stamp_ns


def _msg(pkg, name):
    return f"{pkg}::msg::dds_::{name}_"


@dataclass
class Imu(IdlStruct, typename=_msg("sensor_msgs", "Imu")):
    header: rt.Header = field(default_factory=rt.Header)
    orientation: rt.Quaternion = field(default_factory=rt.Quaternion)
    orientation_covariance: t.array[t.float64, 9] = field(default_factory=lambda: [0.0] * 9)
    angular_velocity: rt.Vector3 = field(default_factory=rt.Vector3)
    angular_velocity_covariance: t.array[t.float64, 9] = field(default_factory=lambda: [0.0] * 9)
    linear_acceleration: rt.Vector3 = field(default_factory=rt.Vector3)
    linear_acceleration_covariance: t.array[t.float64, 9] = field(default_factory=lambda: [0.0] * 9)


@dataclass
class NavSatStatus(IdlStruct, typename=_msg("sensor_msgs", "NavSatStatus")):
    status: t.int8 = 0
    service: t.uint16 = 0


@dataclass
class NavSatFix(IdlStruct, typename=_msg("sensor_msgs", "NavSatFix")):
    header: rt.Header = field(default_factory=rt.Header)
    status: NavSatStatus = field(default_factory=NavSatStatus)
    latitude: t.float64 = 0.0
    longitude: t.float64 = 0.0
    altitude: t.float64 = 0.0
    position_covariance: t.array[t.float64, 9] = field(default_factory=lambda: [0.0] * 9)
    position_covariance_type: t.uint8 = 0


@dataclass
class MagneticField(IdlStruct, typename=_msg("sensor_msgs", "MagneticField")):
    header: rt.Header = field(default_factory=rt.Header)
    magnetic_field: rt.Vector3 = field(default_factory=rt.Vector3)
    magnetic_field_covariance: t.array[t.float64, 9] = field(default_factory=lambda: [0.0] * 9)


@dataclass
class FluidPressure(IdlStruct, typename=_msg("sensor_msgs", "FluidPressure")):
    header: rt.Header = field(default_factory=rt.Header)
    fluid_pressure: t.float64 = 0.0
    variance: t.float64 = 0.0


@dataclass
class TwistWithCovarianceStamped(IdlStruct, typename=_msg("geometry_msgs", "TwistWithCovarianceStamped")):
    header: rt.Header = field(default_factory=rt.Header)
    twist: rt.TwistWithCovariance = field(default_factory=rt.TwistWithCovariance)


NS = "/otter"
STEP_NS = 50_000_000  # 20 Hz
G = 9.81
SENSORS = """origin: {lat_deg: 63.44, lon_deg: 10.40, height_m: 0.0}
water_depth_m: 30
sensors:
  - {name: imu, rate_hz: 20, latency_s: 0.1}
  - {name: gnss, rate_hz: 5, latency_s: 0.2, dual_antenna: {baseline_m: [1.0, 0.0, 0.0], heading: {white_sigma: 0.01}}}
  - {name: imu_arm, type: imu, rate_hz: 20, position_m: [1.0, 0.4, -0.5]}
  - {name: depth, type: pressure, rate_hz: 10, latency_s: 0.05, position_m: [0, 0, 0.2], noise: {white_sigma: 10}}
  - {name: dvl, type: dvl, rate_hz: 10, position_m: [0.3, 0, 0.2], max_range_m: 50, noise: {white_sigma: 0.003}}
  - {name: anemometer, type: wind_sensor, rate_hz: 2, position_m: [0, 0, -1.0], noise: {white_sigma: 0.1}}
"""
# (topic, type, sensor name, period s, latency s)
TOPICS = [
    ("sensors/imu/imu", Imu, "imu", 0.05, 0.1),
    ("sensors/gnss/fix", NavSatFix, "gnss", 0.2, 0.2),
    ("sensors/gnss/vel", TwistWithCovarianceStamped, None, 0.2, 0.2),
    ("sensors/gnss/heading", Imu, "gnss", 0.2, 0.2),
    ("sensors/imu_arm/imu", Imu, "imu_arm", 0.05, 0.0),
    ("sensors/compass/magnetic_field", MagneticField, "compass", 0.1, 0.0),
    ("sensors/depth/pressure", FluidPressure, "depth", 0.1, 0.05),
    ("sensors/dvl/twist", TwistWithCovarianceStamped, "dvl", 0.1, 0.0),
    ("sensors/anemometer/wind", rt.Vector3Stamped, "anemometer", 0.5, 0.0),
]


def run_lockstep(sim, ticks, seed=1):
    text = scenario_yaml(mode="lockstep", rate_hz=20, vessel="otter_consistent", seed=seed,
                         environment="wind: {speed_mps: 5.0, direction_from_deg: 90.0}") + SENSORS
    node = sim(text)
    p = node.peer
    readers = {topic: p.reader(f"{NS}/{topic}", cls, qos=COLLECT_QOS) for topic, cls, *_ in TOPICS}
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    accel = p.reader(f"{NS}/accel", rt.AccelStamped, qos=COLLECT_QOS)
    tf_static = p.reader("/tf_static", rt.TFMessage, qos=TF_STATIC_QOS)
    cmd = p.writer(f"{NS}/cmd_wrench_stamped", rt.WrenchStamped)
    for r in readers.values():
        Peer.wait_matched(r)
    Peer.wait_matched(odom)
    Peer.wait_matched(cmd)
    got = {topic: [] for topic in readers}   # (delivery tick, sample)
    odoms, accels = {}, {}
    tick = -1
    deadline = time.monotonic() + 60
    while tick < ticks:
        o = None
        for s in odom.take(N=10):
            k = stamp_ns(s.header.stamp) // STEP_NS
            if k > tick:
                o, tick = s, k
            odoms[k] = s
        for s in accel.take(N=10):
            accels[stamp_ns(s.header.stamp) // STEP_NS] = s
        if o is None:
            assert time.monotonic() < deadline, "lockstep stalled"
            time.sleep(0.0005)
            continue
        # The node cannot go past this tick until answered: what arrives now was sent with
        # it. Wait for the samples due now (measured latency_s ago at their rate), then a
        # little for any that should not be.
        due = {topic for topic, _, _, period, latency in TOPICS
               if tick * STEP_NS >= latency * 1e9 - 1
               and round(tick * STEP_NS - latency * 1e9) % round(period * 1e9) == 0}
        window = time.monotonic() + 0.5
        seen = set()
        while time.monotonic() < window and not due <= seen:
            for topic, r in readers.items():
                new = r.take(N=100)
                got[topic].extend((tick, s) for s in new)
                if new:
                    seen.add(topic)
            time.sleep(0.0005)
        time.sleep(0.005)
        for topic, r in readers.items():
            got[topic].extend((tick, s) for s in r.take(N=100))
        for s in accel.take(N=10):
            accels[stamp_ns(s.header.stamp) // STEP_NS] = s
        cmd.write(rt.WrenchStamped(header=rt.Header(stamp=o.header.stamp, frame_id=o.child_frame_id),
                                   wrench=rt.Wrench(force=rt.Vector3(60.0, 0.0, 0.0), torque=rt.Vector3(0.0, 0.0, 15.0))))
    statics = Peer.take_until(tf_static, timeout=5.0)
    node.stop()
    return got, odoms, accels, statics


def quat_matrix(q):
    w, x, y, z = q.w, q.x, q.y, q.z
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def vec(v):
    return np.array([v.x, v.y, v.z])


def test_sensor_topics_frames_stamps_latency_lever_arm_and_determinism(sim):
    got, odoms, accels, statics = run_lockstep(sim, 60)
    for topic, cls, name, period, latency in TOPICS:
        samples = got[topic]
        assert samples, f"nothing on {topic}"
        for delivered, s in samples:
            st = stamp_ns(s.header.stamp)
            frame = "world" if name is None else f"otter/{name}"
            assert s.header.frame_id == frame, (topic, s.header.frame_id)
            assert st % int(round(period * 1e9)) == 0, (topic, st)
            # Latency: stamped at the measurement, delivered with the tick latency_s later.
            assert delivered * STEP_NS - st == int(round(latency * 1e9)), (topic, delivered, st)
        # Every sample from the first tick to the end, none lost.
        stamps = [stamp_ns(s.header.stamp) for _, s in samples]
        assert stamps == sorted(set(stamps)), topic
        assert len(stamps) >= int((3.0 - latency) / period) - 1, (topic, len(stamps))
    # REP 145: without an AHRS orientation_covariance[0] = -1; covariances from the data sheet
    # (the catalogue IMU's AHRS: 0.2 deg per axis).
    assert got["sensors/imu_arm/imu"][0][1].orientation_covariance[0] == -1.0
    imu = got["sensors/imu/imu"][0][1]
    assert math.isclose(imu.orientation_covariance[0], 3.49e-3 ** 2, rel_tol=1e-9)
    # Level and nearly at rest at first: the AHRS says heading North, i.e. ENU yaw 90 deg.
    first = quat_matrix(got["sensors/imu/imu"][0][1].orientation)
    assert np.allclose(first @ np.array([1, 0, 0]), [0, 1, 0], atol=0.02)
    assert math.isclose(imu.angular_velocity_covariance[0], (1.2217e-4) ** 2 * 20 + (3.878e-5) ** 2, rel_tol=1e-9)
    fix = got["sensors/gnss/fix"][0][1]
    assert fix.status.status == 0 and fix.status.service == 1 and fix.position_covariance_type == 2
    assert abs(fix.latitude - 63.44) < 1e-3 and abs(fix.longitude - 10.40) < 1e-3
    assert all(s.fluid_pressure > 101_325.0 for _, s in got["sensors/depth/pressure"])

    # /tf_static: base_link -> otter/<name> at the lever arm, FLU (y and z flip).
    transforms = {tr.child_frame_id: tr for m in statics for tr in m.transforms}
    for name, r in [("imu_arm", (1.0, 0.4, -0.5)), ("depth", (0.0, 0.0, 0.2)), ("gnss", (-0.3, 0.0, -0.8))]:
        tr = transforms[f"otter/{name}"]
        assert tr.header.frame_id == "otter/base_link"
        tt = tr.transform.translation
        assert (tt.x, tt.y, tt.z) == (r[0], -r[1], -r[2]), name

    # The IMU at a lever arm in the turn against odometry + acceleration (FLU):
    # f = v_dot + w x v + w_dot x r + w x (w x r) + R^T [0, 0, g].
    r = np.array([1.0, -0.4, 0.5])
    checked = 0
    for _, s in got["sensors/imu_arm/imu"]:
        k = stamp_ns(s.header.stamp) // STEP_NS
        if k < 20 or k not in odoms or k not in accels:
            continue
        o, a = odoms[k], accels[k]
        v, w = vec(o.twist.twist.linear), vec(o.twist.twist.angular)
        vd, wd = vec(a.accel.linear), vec(a.accel.angular)
        rot = quat_matrix(o.pose.pose.orientation)
        f = vd + np.cross(w, v) + np.cross(wd, r) + np.cross(w, np.cross(w, r)) + rot.T @ np.array([0, 0, G])
        meas = vec(s.linear_acceleration)
        assert np.allclose(meas, f, rtol=1e-6, atol=1e-9), (k, meas, f)
        assert np.allclose(vec(s.angular_velocity), w, rtol=1e-6, atol=1e-12)
        checked += 1
    assert checked >= 30
    assert abs(w[2]) > 0.05, "turning"

    # The same seed twice: identical streams.
    again, *_ = run_lockstep(sim, 60)
    for topic in ("sensors/imu/imu", "sensors/gnss/fix", "sensors/compass/magnetic_field"):
        a = [s for _, s in got[topic]]
        b = [s for _, s in again[topic]]
        n = min(len(a), len(b))
        assert n > 5 and a[:n] == b[:n], topic


def test_underwater_gnss_has_no_fix_and_a_dvl_without_bottom_lock_is_silent_and_counted(sim):
    # The REMUS 100 at 5 m: its GNSS antenna is under water; no water depth: no bottom lock.
    text = scenario_yaml(mode="faster_than_realtime", factor=2.0, rate_hz=50, vessel="remus100", namespace="/remus")
    text += "initial: {eta: {down_m: 5.0}}\n"
    node = sim(text)
    p = node.peer
    fix = p.reader("/remus/sensors/gnss/fix", NavSatFix, qos=COLLECT_QOS)
    dvl = p.reader("/remus/sensors/dvl/twist", TwistWithCovarianceStamped, qos=COLLECT_QOS)
    depth = p.reader("/remus/sensors/depth/pressure", FluidPressure, qos=COLLECT_QOS)
    diag = p.reader("/diagnostics", rt.DiagnosticArray, qos=COLLECT_QOS)
    p.wait_remote("pub", "rt/remus/sensors/dvl/twist")
    got = Peer.collect({"fix": fix, "dvl": dvl, "depth": depth, "diag": diag}, 3.0)
    node.stop()
    assert got["fix"] and all(f.status.status == -1 and math.isnan(f.latitude) for f in got["fix"])
    assert not got["dvl"], "a DVL with no bottom in reach publishes nothing"
    # Depth sensor 5 m + its 0.05 m mounting below CO: rho g z above the atmosphere.
    assert all(abs(d.fluid_pressure - (101_325 + 1026 * 9.81 * 5.05)) < 5_000 for d in got["depth"])
    values = {kv.key: kv.value for m in got["diag"] for st in m.status for kv in st.values}
    counts = dict(item.split("=") for item in values["sensor_samples_dropped"].split())
    assert int(counts["dvl"]) > 0 and int(counts["imu"]) == 0, counts


def lockstep_record(sim, ticks, frames="enu_flu", reset_at=None, seed=1):
    """Lockstep run of the sensor scenario, answering every tick with one constant wrench;
    with `reset_at`, `~/reset` is called while the node waits for tick `reset_at`'s answer.
    Returns {topic: [samples]} and the /tf_static transforms by child frame."""
    text = scenario_yaml(mode="lockstep", rate_hz=20, vessel="otter_consistent", seed=seed,
                         ros_extra=f"frames: {frames}",
                         environment="wind: {speed_mps: 5.0, direction_from_deg: 90.0}") + SENSORS
    node = sim(text)
    p = node.peer
    readers = {topic: p.reader(f"{NS}/{topic}", cls, qos=COLLECT_QOS) for topic, cls, *_ in TOPICS}
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    tf_static = p.reader("/tf_static", rt.TFMessage, qos=TF_STATIC_QOS)
    cmd = p.writer(f"{NS}/cmd_wrench_stamped", rt.WrenchStamped)
    reset = p.service_client(f"{NS}/vessel_sim/reset", rt.TriggerRequest, rt.TriggerResponse)
    for r in (*readers.values(), odom, cmd):
        Peer.wait_matched(r)
    got = {topic: [] for topic in readers}
    yaw_nm = 15.0 if frames == "enu_flu" else -15.0  # the same turn to port: the torque is FLU or FRD
    tick = -1
    deadline = time.monotonic() + 60
    while tick < ticks:
        for topic, r in readers.items():
            got[topic].extend(r.take(N=100))
        fresh = [s for s in odom.take(N=10) if stamp_ns(s.header.stamp) // STEP_NS > tick]
        if not fresh:
            assert time.monotonic() < deadline, "lockstep stalled"
            time.sleep(0.0005)
            continue
        o = fresh[-1]
        tick = stamp_ns(o.header.stamp) // STEP_NS
        if tick == reset_at:
            # The node waits for this tick's answer: no tick passes while the reset is served
            # (a repeated request resets the same instant again).
            assert p.call(reset, rt.TriggerRequest()).success
        cmd.write(rt.WrenchStamped(header=rt.Header(stamp=o.header.stamp, frame_id=o.child_frame_id),
                                   wrench=rt.Wrench(force=rt.Vector3(60.0, 0.0, 0.0), torque=rt.Vector3(0.0, 0.0, yaw_nm))))
    # The last ticks' samples (sent after their odometry), on a loaded machine too.
    for topic, samples in Peer.collect(readers, 0.5).items():
        got[topic].extend(samples)
    statics = {tr.child_frame_id: tr for m in Peer.take_until(tf_static, timeout=5.0) for tr in m.transforms}
    node.stop()
    return got, statics


def reading(s):
    """A sensor message without its header: what it measured."""
    return dataclasses.replace(s, header=rt.Header())


def test_reset_restarts_every_sensor_stream_from_the_seed(sim):
    # Reset at tick 50 (2.5 s): after it, the n-th sample of each sensor is bit-identical to
    # its n-th sample of the run, stamped t_reset + n period; samples measured before the
    # reset and still in their latency are delivered after it with their own stamps.
    k_reset, ticks = 50, 100
    got, _ = lockstep_record(sim, ticks, reset_at=k_reset)
    t_reset = k_reset * STEP_NS
    for topic, _cls, _name, period, latency in TOPICS:
        p_ns = int(round(period * 1e9))
        samples = sorted(got[topic], key=lambda s: stamp_ns(s.header.stamp))
        before = [s for s in samples if stamp_ns(s.header.stamp) <= t_reset]
        after = [s for s in samples if stamp_ns(s.header.stamp) > t_reset]
        # Every sample measured before the reset arrived, the last ones (in flight) after it.
        assert [stamp_ns(s.header.stamp) for s in before] == list(range(p_ns, t_reset + 1, p_ns)), topic
        n = min(len(after), len(before))
        assert n >= int((ticks - k_reset) * STEP_NS / p_ns - latency / period) - 1, (topic, n)
        after = after[:n]
        assert [stamp_ns(s.header.stamp) - t_reset for s in after] == [stamp_ns(s.header.stamp) for s in before[:n]], topic
        assert [reading(s) for s in after] == [reading(s) for s in before[:n]], topic
        assert len({str(reading(s)) for s in before}) > 1, f"{topic}: a stream that changes"


def test_ned_frd_sensor_messages_are_the_enu_flu_ones_in_ned_frd_axes(sim):
    # The same seed and commands in lockstep, published once in each convention: every
    # vector flips (x, y, z)_FLU = (x, -y, -z)_FRD, world vectors (x, y, z)_ENU = (E, N, -D),
    # orientations R_ned_frd = A R_enu_flu B; scalars and covariances unchanged.
    enu, enu_tf = lockstep_record(sim, 40, frames="enu_flu")
    ned, ned_tf = lockstep_record(sim, 40, frames="ned_frd")
    a = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    b = np.diag([1, -1, -1])

    def flip(v):
        return np.array([v.x, -v.y, -v.z])

    for topic, _cls, name, *_ in TOPICS:
        by_stamp = {stamp_ns(s.header.stamp): s for s in enu[topic]}
        pairs = [(by_stamp[stamp_ns(s.header.stamp)], s) for s in ned[topic] if stamp_ns(s.header.stamp) in by_stamp]
        assert len(pairs) >= 3, (topic, len(pairs))
        for e, n in pairs:
            assert n.header.frame_id == ("world_ned" if name is None else f"otter/{name}_frd"), n.header.frame_id
            if isinstance(n, Imu):
                assert np.array_equal(vec(n.linear_acceleration), flip(e.linear_acceleration)), topic
                assert np.array_equal(vec(n.angular_velocity), flip(e.angular_velocity)), topic
                assert n.orientation_covariance == e.orientation_covariance, topic
                assert n.linear_acceleration_covariance == e.linear_acceleration_covariance, topic
                if n.orientation_covariance[0] >= 0.0:
                    assert np.allclose(quat_matrix(n.orientation), a @ quat_matrix(e.orientation) @ b, atol=1e-12), topic
            elif isinstance(n, NavSatFix):
                assert reading(n) == reading(e), topic
            elif isinstance(n, MagneticField):
                assert np.array_equal(vec(n.magnetic_field), flip(e.magnetic_field)), topic
            elif isinstance(n, FluidPressure):
                assert reading(n) == reading(e), topic
            elif isinstance(n, TwistWithCovarianceStamped):
                lin_n, lin_e = vec(n.twist.twist.linear), vec(e.twist.twist.linear)
                want = a @ lin_e if name is None else flip(e.twist.twist.linear)  # gnss vel: world
                assert np.array_equal(lin_n, want), topic
                assert list(n.twist.covariance) == list(e.twist.covariance), topic
            else:  # the wind sensor's Vector3Stamped
                assert np.array_equal(vec(n.vector), flip(e.vector)), topic
    # Signs in NED/FRD, from physics: level and nearly at rest the accelerometer reads -g
    # along z (down), the northern-hemisphere field points down (+z), ahead is +x.
    first = sorted(ned["sensors/imu/imu"], key=lambda s: stamp_ns(s.header.stamp))[0]
    assert abs(first.linear_acceleration.z + G) < 0.1, first.linear_acceleration
    assert all(s.magnetic_field.z > 0 for s in ned["sensors/compass/magnetic_field"])
    assert ned["sensors/dvl/twist"][-1].twist.twist.linear.x > 0.1
    # /tf_static: the mountings from base_link_frd at the lever arm as the vessel file gives it (FRD).
    for name, r in [("imu_arm", (1.0, 0.4, -0.5)), ("depth", (0.0, 0.0, 0.2)), ("gnss", (-0.3, 0.0, -0.8))]:
        tr = ned_tf[f"otter/{name}_frd"]
        assert tr.header.frame_id == "otter/base_link_frd"
        tt = tr.transform.translation
        assert (tt.x, tt.y, tt.z) == r, name
        te = enu_tf[f"otter/{name}"].transform.translation
        assert (te.x, te.y, te.z) == (r[0], -r[1], -r[2]), name
