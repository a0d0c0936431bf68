"""Fixtures for the tests against real ROS 2 clients: rclpy from PyPI (Jazzy or Kilted wheels,
one venv per distribution, see tests/run_all.sh) on rmw_fastrtps_cpp, the only RMW the wheels
carry. Everything runs on loopback only, inside `unshare -n` (tests/run_all.sh).

Fixtures:
- `sim` (factory): `sim(scenario_text=None, ros_args=(), domain=None)` starts the node binary on
  a fresh DDS domain and waits until rclpy sees its /clock publisher; returns a `SimNode`
  (`.domain`, `.stop()`, `.log()`, `.summary()`), stopped at teardown.
- `ros` (factory): `ros(domain)` gives a `RosPeer`: an rclpy context, node and executor of its
  own on that domain, shut down at teardown.
- `example` (factory): `example(path, *ros_args, domain=...)` runs an examples/*/node.py as the
  docs/controllers.md does (`python3 node.py --ros-args ...`) with this venv's interpreter, stopped at teardown.
"""

import functools
import itertools
import json
import os
import pathlib
import random
import signal
import subprocess
import sys
import tempfile
import time

import pytest

# The wheels carry Fast DDS only; say so before rclpy loads its RMW.
os.environ.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")

import rclpy  # noqa: E402
from rclpy.context import Context  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
SCENARIOS = EXAMPLES / "scenarios"


def sim_binary():
    return pathlib.Path(os.environ.get("VESSEL_SIM_BIN", REPO / "target" / "release" / "vessel-sim"))


@functools.lru_cache(maxsize=None)
def distro():
    """The distribution these wheels are (`jazzy`, `kilted`), from rclpy's own package."""
    from importlib.metadata import PackageNotFoundError, version

    for name in ("jazzy", "kilted"):
        try:
            version(f"ros-{name}-rclpy")
            return name
        except PackageNotFoundError:
            pass
    return "unknown"


# Domains 0..232 are valid for the default port mapping. The distributions run side by side
# (tests/rclpy/run.sh), each in 90 domains of its own; a random start keeps an aborted earlier
# run off this run's domains.
_REGION = {"jazzy": 20, "kilted": 110}
_domains = itertools.count(random.randint(0, 89))


def next_domain():
    return _REGION.get(distro(), 20) + next(_domains) % 90


_names = itertools.count(1)


def stamp_ns(t):
    return t.sec * 1_000_000_000 + t.nanosec


class RosPeer:
    """An rclpy node of its own context on one domain, spun by hand (`spin_for`, `spin_until`)."""

    def __init__(self, domain, name="peer", parameter_overrides=None, use_sim_time=False):
        self.domain = domain
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        params = list(parameter_overrides or [])
        if use_sim_time:
            params.append(Parameter("use_sim_time", Parameter.Type.BOOL, True))
        # One name per process: rcl's rosout keeps one logger per node name.
        self.node = rclpy.create_node(f"{name}_{next(_names)}", context=self.context, parameter_overrides=params)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_for(self, seconds):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=min(0.02, max(0.0, deadline - time.monotonic())))

    def spin_until(self, pred, timeout=10.0, what="condition"):
        deadline = time.monotonic() + timeout
        while not pred():
            if time.monotonic() > deadline:
                raise AssertionError(f"{what}: not within {timeout} s")
            self.executor.spin_once(timeout_sec=0.02)

    def collector(self, msg_type, topic, qos=10):
        """A subscription that appends every message to the returned list."""
        got = []
        self.node.create_subscription(msg_type, topic, got.append, qos)
        return got

    def call(self, client, request, timeout=10.0):
        """Wait for the service, call it, return the response (asserts it came)."""
        assert client.wait_for_service(timeout_sec=timeout), f"{client.srv_name}: no server"
        future = client.call_async(request)
        self.executor.spin_until_future_complete(future, timeout_sec=timeout)
        assert future.done(), f"{client.srv_name}: no answer within {timeout} s"
        return future.result()

    def shutdown(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


class SimNode:
    """A running vessel-sim process on its own domain."""

    def __init__(self, proc, domain, logfile):
        self.proc = proc
        self.domain = domain
        self._logfile = logfile

    def log(self):
        self._logfile.flush()
        return pathlib.Path(self._logfile.name).read_text(errors="replace")

    def alive(self):
        return self.proc.poll() is None

    def wait(self, timeout):
        """Wait for the node to end by itself (its duration_s), asserting a clean exit."""
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"vessel-sim still running after {timeout} s:\n{self.log()[-3000:]}")
        assert rc == 0, f"vessel-sim exited with {rc}:\n{self.log()[-3000:]}"

    def summary(self):
        """The node's exit summary (JSON on its last line of that kind)."""
        for line in reversed(self.log().splitlines()):
            if '"summary":"vessel-sim"' in line:
                return json.loads(line[line.index("{"):])
        return {}

    def stop(self, timeout=5.0):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


def _child_env(domain):
    env = dict(os.environ)
    env.update({"ROS_DOMAIN_ID": str(domain), "RUST_LOG": "warn,rustdds=error", "ROS_DISTRO": distro(),
                "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp", "PYTHONUNBUFFERED": "1",
                "PYTHONFAULTHANDLER": "1"})
    env.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
    env.pop("ROS_LOCALHOST_ONLY", None)
    return env


@pytest.fixture
def ros():
    peers = []

    def factory(domain, **kw):
        p = RosPeer(domain, **kw)
        peers.append(p)
        return p

    yield factory
    for p in peers:
        p.shutdown()


@pytest.fixture
def sim(ros):
    started = []

    def factory(scenario_text=None, ros_args=(), domain=None, timeout=20.0):
        domain = next_domain() if domain is None else domain
        tmpdir = pathlib.Path(tempfile.mkdtemp(prefix="vessel-sim-rclpy-"))
        args = [str(sim_binary()), "run"]
        if scenario_text is not None:
            (tmpdir / "scenario.yaml").write_text(scenario_text)
            args.append(str(tmpdir / "scenario.yaml"))
        if ros_args:
            args += ["--ros-args", *ros_args]
        logfile = open(tmpdir / "node.log", "w+")
        proc = subprocess.Popen(args, stdout=logfile, stderr=subprocess.STDOUT, env=_child_env(domain), cwd=tmpdir)
        node = SimNode(proc, domain, logfile)
        started.append(node)
        probe = ros(domain, name="probe")
        deadline = time.monotonic() + timeout
        while probe.node.count_publishers("/clock") < 1:
            if proc.poll() is not None:
                raise AssertionError(f"vessel-sim exited with {proc.returncode}:\n{node.log()}")
            if time.monotonic() > deadline:
                raise AssertionError(f"vessel-sim not discovered within {timeout} s:\n{node.log()}")
            probe.spin_for(0.05)
        return node

    yield factory
    for node in started:
        node.stop()


class ExampleNode:
    """An example controller process (examples/*/node.py) with its output kept."""

    def __init__(self, proc, logfile):
        self.proc = proc
        self._logfile = logfile

    def log(self):
        self._logfile.flush()
        return pathlib.Path(self._logfile.name).read_text(errors="replace")

    def stop(self, sig=signal.SIGINT, timeout=10.0):
        """Send `sig` and wait; returns the exit code (None if it had to be killed)."""
        if self.proc.poll() is not None:
            return self.proc.returncode
        self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            # SIGABRT: faulthandler (PYTHONFAULTHANDLER) writes where it hung into the log.
            self.proc.send_signal(signal.SIGABRT)
            try:
                self.proc.wait(3.0)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
            return None


@pytest.fixture
def example():
    started = []

    def factory(relpath, *ros_args, domain):
        tmpdir = pathlib.Path(tempfile.mkdtemp(prefix="vessel-sim-example-"))
        logfile = open(tmpdir / "example.log", "w+")
        args = [sys.executable, str(EXAMPLES / relpath)]
        if ros_args:
            args += ["--ros-args", *ros_args]
        proc = subprocess.Popen(args, stdout=logfile, stderr=subprocess.STDOUT, env=_child_env(domain), cwd=REPO)
        e = ExampleNode(proc, logfile)
        started.append(e)
        return e

    yield factory
    for e in started:
        e.stop()
