"""The publish rate: without ros.publish_rate_hz the node publishes the state at the largest
rate not above 50 Hz that divides simulation.rate_hz (20 Hz at rate_hz 20, 30 Hz at 60) and
`check` says so; a set rate that does not divide it is refused with the file, the line, both
keys and the nearest rates that do. The odometry's rate is measured on the simulation clock
(its stamps) by a cyclonedds peer; `batch`'s MCAP holds the state at the same rate."""

import subprocess

from rosbags.rosbag2 import Reader

import ros_types as rt
from conftest import COLLECT_QOS, Peer, sim_binary, stamp_ns


def _text(rate_hz, ros_extra=""):
    # No ros.publish_rate_hz unless `ros_extra` sets one.
    return (f"simulation:\n  rate_hz: {rate_hz}\n  mode: faster_than_realtime\n  real_time_factor: 2\n"
            f"ros:\n  namespace: /otter\n  service_mapping: cyclonedds\n{ros_extra}vessel: otter\n")


def _check(tmp_path, text):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    return path, subprocess.run([str(sim_binary()), "check", str(path)], capture_output=True, text=True, timeout=60)


def _odom_period_ns(sim, text, seconds=2.0):
    node = sim(text)
    odom = node.peer.reader("/otter/odom", rt.Odometry, qos=COLLECT_QOS)
    Peer.wait_matched(odom)
    got = Peer.collect({"o": odom}, seconds)["o"]
    node.stop()
    stamps = sorted({stamp_ns(o.header.stamp) for o in got})
    assert len(stamps) > 10, len(stamps)
    return {b - a for a, b in zip(stamps, stamps[1:])}, len(got), len(stamps)


def test_rate_hz_20_publishes_at_20_hz_and_check_says_so(sim, tmp_path):
    _, r = _check(tmp_path, _text(20))
    assert r.returncode == 0, r.stderr
    assert ("publish rate: 20 Hz, every 1 tick(s) of simulation.rate_hz = 20 Hz "
            "(ros.publish_rate_hz not set: the highest rate up to 50 Hz that divides it)") in r.stdout, r.stdout
    periods, n, distinct = _odom_period_ns(sim, _text(20))
    print(f"rate_hz 20: {n} odometry samples, {distinct} stamps, periods {sorted(periods)} ns")
    assert periods == {50_000_000}, periods


def test_rate_hz_60_publishes_at_30_hz(sim, tmp_path):
    _, r = _check(tmp_path, _text(60))
    assert r.returncode == 0 and "publish rate: 30 Hz, every 2 tick(s) of simulation.rate_hz = 60 Hz" in r.stdout, r
    periods, _, _ = _odom_period_ns(sim, _text(60))
    # 2 ticks of 1/60 s each, to the nanosecond the stamps carry.
    assert periods <= {33_333_333, 33_333_334} and periods, periods


def test_a_set_rate_that_does_not_divide_is_refused_with_the_line_and_the_rates_that_do(tmp_path):
    text = _text(20, "  publish_rate_hz: 15\n")
    path, r = _check(tmp_path, text)
    line = text.splitlines().index("  publish_rate_hz: 15") + 1
    assert r.returncode == 2, r
    assert (f"{path}:{line}: ros.publish_rate_hz: 15 Hz does not divide simulation.rate_hz = 20 Hz (line 2)"
            in r.stderr), r.stderr
    assert ("the nearest rates that do are 10 Hz and 20 Hz; or leave ros.publish_rate_hz out to publish at 20 Hz"
            in r.stderr), r.stderr


def test_batch_records_the_state_at_the_chosen_rate(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(_text(40))
    out = tmp_path / "run.mcap"
    subprocess.run([str(sim_binary()), "batch", str(path), "--duration", "2", "--out", str(out)], check=True,
                   timeout=120)
    with Reader(out) as bag:
        times = [t for c, t, _ in bag.messages() if c.topic == "/otter/odom"]
    # 40 Hz for 2 s: t = 0, 25 ms, ..., 2 s.
    assert times == [k * 25_000_000 for k in range(81)], times[:5]
