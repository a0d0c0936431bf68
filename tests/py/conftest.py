"""Fixtures for DDS integration tests against the vessel-sim node.

The peer is the `cyclonedds` Python package, an implementation independent of the
node's RustDDS. Everything runs on loopback only: tests/run_all.sh starts pytest inside
`unshare -n` with lo up and a multicast route; the Cyclone config below also pins the
peer to `lo`. Each node gets its own DDS domain so tests cannot hear each other.

Fixtures:
- `sim` (factory): `sim(scenario_text=None, ros_args=(), extra_args=(), env=None)` starts
  the node binary on a fresh domain and waits until its /clock writer is discovered;
  returns a `SimNode` (`.domain`, `.peer`, `.stop()`, `.log()`), stopped at teardown.
- `Peer` (class): a participant on one domain with ROS 2 default QoS readers/writers,
  discovery waits that assert match counts, and service calls in the Cyclone mapping.
"""

import itertools
import os
import pathlib
import random
import signal
import subprocess
import tempfile
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

# Pin the peer to loopback before cyclonedds reads its configuration. Multicast on lo
# (run_all.sh adds the route) plus a unicast peer so that discovery works either way.
_CYCLONE_XML = """<CycloneDDS><Domain id="any">
  <General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
    <Peers><Peer address="127.0.0.1"/></Peers></Discovery>
</Domain></CycloneDDS>"""
os.environ.setdefault("CYCLONEDDS_URI", _CYCLONE_XML)

from cyclonedds.builtin import (  # noqa: E402
    BuiltinDataReader,
    BuiltinTopicDcpsPublication,
    BuiltinTopicDcpsSubscription,
)
from cyclonedds.core import Policy, Qos  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from cyclonedds.util import duration  # noqa: E402

import ros_types as rt  # noqa: E402


def reference_dir():
    """The repository's reference data (tests/data/reference; each folder's README.md says
    where its files came from)."""
    return REPO / "tests" / "data" / "reference"


def sim_binary():
    return pathlib.Path(os.environ.get("VESSEL_SIM_BIN", REPO / "target" / "release" / "vessel-sim"))


# rclcpp's default QoS: reliable, volatile, keep-last 10.
ROS_DEFAULT_QOS = Qos(
    Policy.Reliability.Reliable(duration(milliseconds=100)),
    Policy.Durability.Volatile,
    Policy.History.KeepLast(10),
)
# Deep history for test readers that collect a window of samples.
COLLECT_QOS = Qos(
    Policy.Reliability.Reliable(duration(milliseconds=100)),
    Policy.Durability.Volatile,
    Policy.History.KeepLast(1000),
)
# What /tf_static uses in ROS 2 (tf2_ros::StaticTransformBroadcaster): transient local, keep-last 1.
TF_STATIC_QOS = Qos(
    Policy.Reliability.Reliable(duration(milliseconds=100)),
    Policy.Durability.TransientLocal,
    Policy.History.KeepLast(1),
)

# Domains 0..232 are valid for the default port mapping; start somewhere random so that
# an aborted earlier run on the same machine cannot share a domain with this one.
_domains = itertools.count(random.randint(20, 150))


def next_domain():
    return next(_domains) % 200 + 20


class Peer:
    """One cyclonedds participant speaking ROS 2 conventions."""

    def __init__(self, domain):
        self.domain = domain
        self.dp = DomainParticipant(domain)
        self._topics = {}
        self._pubs = BuiltinDataReader(self.dp, BuiltinTopicDcpsPublication)
        self._subs = BuiltinDataReader(self.dp, BuiltinTopicDcpsSubscription)
        self.publications = {}  # key -> sample (topic_name, type_name, ...)
        self.subscriptions = {}

    def topic(self, name, cls):
        key = (name, cls)
        if key not in self._topics:
            self._topics[key] = Topic(self.dp, name, cls)
        return self._topics[key]

    def reader(self, ros_name, cls, qos=ROS_DEFAULT_QOS):
        """A reader on ROS topic `ros_name` (absolute, e.g. '/otter/odom')."""
        return DataReader(self.dp, self.topic("rt" + ros_name, cls), qos=qos)

    def writer(self, ros_name, cls, qos=ROS_DEFAULT_QOS):
        return DataWriter(self.dp, self.topic("rt" + ros_name, cls), qos=qos)

    # --- discovery ---------------------------------------------------------------------
    def refresh_discovery(self):
        for s in self._pubs.take(N=1000):
            if getattr(s, "topic_name", None) is not None:
                self.publications[s.key] = s
        for s in self._subs.take(N=1000):
            if getattr(s, "topic_name", None) is not None:
                self.subscriptions[s.key] = s

    def remote(self, kind, dds_topic):
        """Remote endpoints (not this participant's) on `dds_topic`: list of samples."""
        self.refresh_discovery()
        table = self.publications if kind == "pub" else self.subscriptions
        mine = self.dp.guid
        return [s for s in table.values() if s.topic_name == dds_topic and s.participant_key != mine]

    def wait_remote(self, kind, dds_topic, count=1, timeout=15.0):
        """Wait until at least `count` remote writers/readers exist on `dds_topic`."""
        deadline = time.monotonic() + timeout
        while True:
            found = self.remote(kind, dds_topic)
            if len(found) >= count:
                return found
            if time.monotonic() > deadline:
                raise AssertionError(f"{kind} on {dds_topic}: {len(found)} found, {count} expected")
            time.sleep(0.05)

    @staticmethod
    def wait_matched(entity, count=1, timeout=10.0):
        """Wait until a local reader/writer has matched `count` remote endpoints."""
        deadline = time.monotonic() + timeout
        getter = (
            entity.get_subscription_matched_status
            if isinstance(entity, DataReader)
            else entity.get_publication_matched_status
        )
        while True:
            n = getter().current_count
            if n >= count:
                return n
            if time.monotonic() > deadline:
                raise AssertionError(f"matched {n} endpoints, {count} expected")
            time.sleep(0.02)

    # --- reading -----------------------------------------------------------------------
    @staticmethod
    def take_until(reader, pred=lambda s: True, timeout=10.0, count=1):
        """Take samples until `count` satisfy `pred`; returns those samples."""
        got = []
        deadline = time.monotonic() + timeout
        while len(got) < count:
            for s in reader.take(N=100):
                if pred(s):
                    got.append(s)
            if len(got) >= count:
                break
            if time.monotonic() > deadline:
                raise AssertionError(f"{len(got)} of {count} samples before the timeout")
            time.sleep(0.005)
        return got

    @staticmethod
    def collect(readers, seconds):
        """Take from every reader in turn for `seconds`: {key: [samples]} over one window."""
        out = {k: [] for k in readers}
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            for k, r in readers.items():
                out[k].extend(r.take(N=1000))
            time.sleep(0.002)
        return out

    @staticmethod
    def latest(reader, timeout=5.0):
        """The newest sample available (waits for at least one)."""
        deadline = time.monotonic() + timeout
        last = None
        while last is None:
            for s in reader.take(N=1000):
                last = s
            if last is None:
                if time.monotonic() > deadline:
                    raise AssertionError("no sample before the timeout")
                time.sleep(0.005)
        return last

    # --- services (rmw_cyclonedds mapping: a 16-byte header in the payload) -------------
    _seq = itertools.count(1)
    _settled = set()

    def service_client(self, ros_service, req_cls, resp_cls):
        req_topic = Topic(self.dp, "rq" + ros_service + "Request", req_cls)
        resp_topic = Topic(self.dp, "rr" + ros_service + "Reply", resp_cls)
        w = DataWriter(self.dp, req_topic, qos=ROS_DEFAULT_QOS)
        r = DataReader(self.dp, resp_topic, qos=ROS_DEFAULT_QOS)
        return w, r

    def call(self, client, request, timeout=10.0, resend_s=0.3):
        """Send `request` (a *Request struct with the Cyclone header) and wait for its reply.

        Discovery is asymmetric: our side may see the match before the node's reply writer
        has matched our reader, and a reply to a reader it does not know yet is lost
        (volatile). So until a client has had its first reply, its request is sent again
        (with a new sequence number) every `resend_s` until one is answered: a client's
        first request must be idempotent (a query, a pause, a refused step)."""
        w, r = client
        self.wait_matched(w, 1, timeout)
        self.wait_matched(r, 1, timeout)
        guid_low = list(self.dp.guid.bytes[8:16])
        first = id(w) not in self._settled
        sent = set()
        deadline = time.monotonic() + timeout
        while True:
            seq = next(Peer._seq)
            request.client_guid_low = guid_low
            request.seq_high, request.seq_low = seq >> 32, seq & 0xFFFFFFFF
            sent.add(seq & 0xFFFFFFFF)
            w.write(request)
            wait = min(resend_s, deadline - time.monotonic()) if first else deadline - time.monotonic()
            try:
                got = self.take_until(r, lambda s: s.seq_low in sent and list(s.client_guid_low) == guid_low,
                                      max(wait, 0.0))
            except AssertionError:
                if time.monotonic() >= deadline:
                    raise AssertionError(f"no reply within {timeout} s ({len(sent)} requests sent)") from None
                continue
            self._settled.add(id(w))
            return got[0]


class SimNode:
    """A running vessel-sim process on its own domain, with a peer participant."""

    def __init__(self, proc, domain, logfile, peer):
        self.proc = proc
        self.domain = domain
        self._logfile = logfile
        self.peer = peer

    def log(self):
        self._logfile.flush()
        return pathlib.Path(self._logfile.name).read_text(errors="replace")

    def alive(self):
        return self.proc.poll() is None

    def stop(self, timeout=5.0):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


def start_node(scenario_text=None, ros_args=(), extra_args=(), env=None, domain=None, peer=None,
               ready_topic="rt/clock", timeout=20.0):
    """Start vessel-sim with `scenario_text` (YAML) or the embedded default scenario."""
    domain = next_domain() if domain is None else domain
    args = [str(sim_binary()), "run"]
    tmpdir = tempfile.mkdtemp(prefix="vessel-sim-test-")
    if scenario_text is not None:
        path = pathlib.Path(tmpdir) / "scenario.yaml"
        path.write_text(scenario_text)
        args.append(str(path))
    args += list(extra_args)
    if ros_args:
        args += ["--ros-args", *ros_args]
    full_env = dict(os.environ)
    full_env.update({"ROS_DOMAIN_ID": str(domain), "RUST_LOG": "warn,rustdds=error", "ROS_DISTRO": "jazzy"})
    full_env.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
    full_env.pop("ROS_LOCALHOST_ONLY", None)
    full_env.update(env or {})
    logfile = open(pathlib.Path(tmpdir) / "node.log", "w+")
    proc = subprocess.Popen(args, stdout=logfile, stderr=subprocess.STDOUT, env=full_env, cwd=tmpdir)
    peer = peer or Peer(domain)
    node = SimNode(proc, domain, logfile, peer)
    if ready_topic:
        deadline = time.monotonic() + timeout
        while not peer.remote("pub", ready_topic):
            if proc.poll() is not None:
                raise AssertionError(f"vessel-sim exited with {proc.returncode}:\n{node.log()}")
            if time.monotonic() > deadline:
                node.stop()
                raise AssertionError(f"vessel-sim not discovered within {timeout} s:\n{node.log()}")
            time.sleep(0.05)
    return node


@pytest.fixture
def sim():
    started = []

    def factory(*a, **kw):
        node = start_node(*a, **kw)
        started.append(node)
        return node

    yield factory
    for node in started:
        node.stop()


@pytest.fixture(scope="session")
def binary():
    path = sim_binary()
    assert path.is_file(), f"{path} missing: build with `cargo build --release` first"
    return path


def scenario_yaml(mode="faster_than_realtime", rate_hz=100, publish_rate_hz=None, factor=5.0, namespace="/otter",
                  vessel="otter", duration_s=None, lockstep_timeout_s=1.0, ros_extra="", environment=None, seed=1):
    """A scenario for tests (calm water by default): the Otter on the node's defaults."""
    publish_rate_hz = publish_rate_hz or rate_hz
    lines = [
        "simulation:",
        f"  rate_hz: {rate_hz}",
        f"  mode: {mode}",
        f"  real_time_factor: {factor}",
        f"  seed: {seed}",
        f"  lockstep_timeout_s: {lockstep_timeout_s}",
    ]
    if duration_s is not None:
        lines.append(f"  duration_s: {duration_s}")
    lines += ["ros:", f"  namespace: {namespace}", f"  publish_rate_hz: {publish_rate_hz}", "  service_mapping: cyclonedds"]
    lines += ["  " + l for l in ros_extra.splitlines() if l.strip()]
    lines += [f"vessel: {vessel}"]
    if environment:
        lines += ["environment:"] + ["  " + l for l in environment.splitlines()]
    return "\n".join(lines) + "\n"


def stamp_ns(t):
    return t.sec * 1_000_000_000 + t.nanosec


class LockstepController:
    """A controller in lockstep: for every odometry sample (tick k) it answers with a
    `cmd_wrench_stamped` stamped with tick k's time; `law(odom) -> (force, torque)` in FLU."""

    def __init__(self, peer, ns, law):
        self.peer = peer
        self.law = law
        self.odom = peer.reader(f"{ns}/odom", rt.Odometry, qos=COLLECT_QOS)
        self.accel = peer.reader(f"{ns}/accel", rt.AccelStamped, qos=COLLECT_QOS)
        self.cmd = peer.writer(f"{ns}/cmd_wrench_stamped", rt.WrenchStamped)
        Peer.wait_matched(self.odom)
        Peer.wait_matched(self.cmd)
        self.odoms = []
        self.accels = []

    def run(self, ticks, timeout=20.0):
        deadline = time.monotonic() + timeout
        while len(self.odoms) < ticks:
            got = self.odom.take(N=100)
            self.accels.extend(self.accel.take(N=100))
            for o in got:
                self.odoms.append(o)
                force, torque = self.law(o)
                self.cmd.write(rt.WrenchStamped(
                    header=rt.Header(stamp=o.header.stamp, frame_id=o.child_frame_id),
                    wrench=rt.Wrench(force=rt.Vector3(*force), torque=rt.Vector3(*torque))))
            if not got:
                if time.monotonic() > deadline:
                    raise AssertionError(f"lockstep: {len(self.odoms)} of {ticks} ticks before the timeout")
                time.sleep(0.0005)
        time.sleep(0.05)
        self.accels.extend(self.accel.take(N=1000))
        return self.odoms
