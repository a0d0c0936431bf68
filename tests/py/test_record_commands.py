"""`vessel-sim run --record`: the bag holds the commands the node receives beside what it
publishes, as `ros2 bag record -a` would: a closed loop in lockstep (a cyclonedds peer
answering each tick on `thrusters/cmd`, and sending `cmd_wrench` and one thruster's own
topic), read back with rosbags (each command topic, in its own type, with the values sent,
logged at its receive time on the simulation clock), and plotted by tools/plot.py (the
thruster-command panel drawn from the bag's commands)."""

import time

import numpy as np
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

import loop_support as ls
import plot
import ros_types as rt
from conftest import COLLECT_QOS, Peer, scenario_yaml, stamp_ns

NS = "/otter"
TICKS = 120


def _speeds(k):
    """The array's shaft speeds answering tick k (rad/s, port then starboard)."""
    return (40.0 + 0.5 * k, 60.0 - 0.25 * k)


def test_a_closed_loop_bag_holds_the_commands_sent_and_plots_them(sim, tmp_path):
    bag = tmp_path / "run.mcap"
    node = sim(scenario_yaml(mode="lockstep", rate_hz=50, lockstep_timeout_s=5.0), extra_args=["--record", str(bag)])
    p = node.peer
    odom = p.reader(f"{NS}/odom", rt.Odometry, qos=COLLECT_QOS)
    array = p.writer(f"{NS}/thrusters/cmd", rt.Float64MultiArray)
    wrench = p.writer(f"{NS}/cmd_wrench", rt.Wrench)
    port = p.writer(f"{NS}/thrusters/port/cmd", rt.Float64)
    for e in (odom, array, wrench, port):
        Peer.wait_matched(e)
    sent_arrays, sent_wrenches, sent_port = [], [], []
    answered = 0
    deadline = time.monotonic() + 60
    while answered < TICKS:
        got = odom.take(N=100)
        for o in got:
            k = round(stamp_ns(o.header.stamp) / 20_000_000)
            if k % 10 == 5:
                # Before the tick's answer: the node has it when it steps.
                w = rt.Wrench(force=rt.Vector3(float(k), 0.0, 0.0), torque=rt.Vector3(0.0, 0.0, -0.1 * k))
                wrench.write(w)
                sent_wrenches.append((float(k), -0.1 * k))
            if k == 60:
                port.write(rt.Float64(data=33.0))
                sent_port.append(33.0)
            m = ls.thruster_array(rt, _speeds(k), o.header.stamp)
            array.write(m)
            sent_arrays.append((m.layout.dim[0].label, tuple(m.data)))
            answered += 1
        if not got:
            assert time.monotonic() < deadline, f"lockstep: {answered} of {TICKS} ticks answered"
            time.sleep(0.0005)
    time.sleep(0.3)
    node.stop()

    store = get_typestore(Stores.ROS2_JAZZY)
    with Reader(bag) as r:
        conns = {c.topic: c for c in r.connections}
        msgs = {}
        for c, t, raw in r.messages():
            msgs.setdefault(c.topic, []).append((t, store.deserialize_cdr(raw, c.msgtype)))
    # Each command topic in its own type, its schema ROS 2's definition, beside the state.
    for topic, ros_type in ((f"{NS}/thrusters/cmd", "std_msgs/msg/Float64MultiArray"),
                            (f"{NS}/cmd_wrench", "geometry_msgs/msg/Wrench"),
                            (f"{NS}/thrusters/port/cmd", "std_msgs/msg/Float64")):
        assert topic in conns, f"{topic} not in the bag: {sorted(conns)}"
        assert conns[topic].msgtype == ros_type, topic
        assert conns[topic].msgdef.data == store.generate_msgdef(ros_type, ros_version=2)[0], topic
    assert f"{NS}/odom" in conns and "/clock" in conns
    # Topics the controller never wrote are not in the bag.
    assert f"{NS}/cmd_wrench_stamped" not in conns

    # The values sent, every one (the last answers may arrive after the node stopped).
    arrays = [(m.layout.dim[0].label, tuple(m.data)) for _, m in msgs[f"{NS}/thrusters/cmd"]]
    assert len(arrays) >= TICKS - 5
    assert set(arrays) <= set(sent_arrays)
    assert len(set(arrays)) >= TICKS - 5
    for label, data in arrays:
        k = round(float(label.split("=")[1]) / 0.02)
        assert data == _speeds(k), (label, data)
    # Logged at their receive time on the simulation clock: lockstep answers arrive while
    # the node holds the tick they answer, so each is logged at the stamp it carries.
    for t, m in msgs[f"{NS}/thrusters/cmd"]:
        label = m.layout.dim[0].label
        sec, nsec = label.split("=")[1].split(".")
        assert t == int(sec) * 1_000_000_000 + int(nsec), (t, label)
    wrenches = [(m.force.x, m.torque.z) for _, m in msgs[f"{NS}/cmd_wrench"]]
    assert wrenches == sent_wrenches[:len(wrenches)] and len(wrenches) >= len(sent_wrenches) - 1
    assert [m.data for _, m in msgs[f"{NS}/thrusters/port/cmd"]] == sent_port
    # A wrench sent while the node holds tick k (k = 5, 15, ...) is received then or
    # later (another writer than the answer's: DDS does not order the two), and before the
    # next one is sent ten ticks on.
    for t, m in msgs[f"{NS}/cmd_wrench"]:
        k = round(m.force.x)
        assert k * 20_000_000 <= t < (k + 10) * 20_000_000, (t, k)

    # tools/plot.py: the figures written, the thruster panel drawn from those commands.
    out = tmp_path / "plots"
    assert plot.main([str(bag), "--out", str(out), "--namespace", "otter", "--thruster-names", "port", "starboard"]) == 0
    assert (out / "thrusters.png").stat().st_size > 10_000
    run = plot.load(bag, "otter", "jazzy", ("port", "starboard"))
    figs = plot.make_figures(run)
    ax = figs["thrusters.png"].axes[0]
    labels = [line.get_label() for line in ax.lines]
    assert labels[:2] == ["port command", "starboard command"], labels
    t_cmd, port_cmd = run["cmd_port_t"], run["cmd_port"]
    k = np.round(t_cmd / 0.02).astype(int)
    assert np.array_equal(port_cmd, 40.0 + 0.5 * k)
    assert not [tx for tx in ax.texts if "no thruster commands" in tx.get_text()]


def test_a_bag_without_commands_says_so_on_the_panel(tmp_path):
    import subprocess
    from conftest import sim_binary
    scen = tmp_path / "s.yaml"
    scen.write_text(scenario_yaml(vessel="otter"))
    bag = tmp_path / "batch.mcap"
    subprocess.run([str(sim_binary()), "batch", str(scen), "--duration", "2", "--out", str(bag)], check=True)
    run = plot.load(bag, "otter")
    ax = plot.make_figures(run)["thrusters.png"].axes[0]
    assert not ax.lines
    assert [tx.get_text() for tx in ax.texts] == ["no thruster commands in this recording"]
