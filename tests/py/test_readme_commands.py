"""Every command in README.md's ```bash blocks, run as a user runs it, so that the guide cannot
drift from the program.

The commands are read from the README itself (a trailing backslash continues a line, `#` starts
a comment, `&&` chains) and each is matched to a handler below that runs it and judges what it
did; a command no handler knows fails its test, naming the README line, so a new command in
the README needs a handler here. They run in README order in one temporary folder, in which
`target`, `config`, `examples`, `tools`, `tests`, `.venv` and `.venv-jazzy` are links to the
repository's, so `target/release/vessel-sim` is the release build and what a command writes
stays in the folder. Cargo commands run in the repository. DDS commands run in the network
namespace this phase of tests/run_all.sh runs in, each node on a DDS domain of its own.

How each kind is judged:
- `cargo build --release`: exits 0 (the build is fresh here) and leaves the binary.
- A node (`cargo run --release`, `vessel-sim [run] ...`) runs until stopped: it must print the
  names of its scenario's vessels (and the namespace given with `-r __ns:=`) within its first
  seconds, still run a second later, and exit 0 on SIGINT; `--record F` must leave a complete
  MCAP file.
- `check`: exits 0 and names the vessel; `batch`: exits 0 and writes the format `--out` names;
  `vessel clarke83`: exits 0 and writes a vessel file a scenario loads; `sweep`: its first shard
  of 24 runs (the whole sweep is minutes of CPU), which must end ok with one summary row per run.
- `tools/plot.py`: exits 0 and writes its four PNGs, among them every image of
  docs/figures/quickstart/ the README shows.
- `examples/first_run.py`: against the README's node before it (started here), it must print the
  Otter under way (surge > 1 m/s, then turning to starboard as its propellers command: the
  heading grows by more than 10 deg over the next two seconds) and a real-time factor from
  /diagnostics within its first seconds, and exit 0 on SIGINT (Ctrl-C).
- `pip install` lines: not run again (the suite's venvs were made from the same lists): every
  package a line names must be pinned in the suite's requirements and installed in that venv,
  and the rclpy line must provide every ROS package the examples import and every message
  package of the README's topic table that PyPI has.
- `bash tests/run_all.sh`: the running suite itself; checked to parse (`bash -n`).
"""

import ast
import json
import os
import pathlib
import re
import shlex
import signal
import subprocess
import sys
import time
from dataclasses import dataclass

import pytest
import yaml

from conftest import next_domain

REPO = pathlib.Path(__file__).resolve().parents[2]
README = REPO / "README.md"
LINKED = ("target", "config", "examples", "tools", "tests", ".venv", ".venv-jazzy")
MCAP_MAGIC = b"\x89MCAP0\r\n"
NPY_MAGIC = b"\x93NUMPY"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
PLOTS = ("track.png", "heading_speed.png", "environment.png", "thrusters.png")


@dataclass
class Command:
    line: int  # where it starts in README.md
    text: str  # as written, continuations joined, comment kept
    chain: list  # argv of each `&&`-joined part, comment removed

    def __str__(self):
        return f"README.md:{self.line}: {self.text}"


def readme_commands(text):
    """The commands of the ```bash blocks, in order."""
    commands, block, pending = [], False, None
    for number, line in enumerate(text.split("\n"), 1):
        if line.startswith("```"):
            block = line.strip() == "```bash" if not block else False
            continue
        if not block or (pending is None and not line.strip()):
            continue
        start, joined = (number, line) if pending is None else (pending[0], pending[1] + " " + line.strip())
        if joined.endswith("\\"):
            pending = (start, joined[:-1].rstrip())
            continue
        pending = None
        argv = shlex.split(joined, comments=True)
        chain, part = [], []
        for a in argv:
            if a == "&&":
                chain.append(part)
                part = []
            else:
                part.append(a)
        chain.append(part)
        commands.append(Command(start, joined, chain))
    return commands


COMMANDS = readme_commands(README.read_text())


# ---------------------------------------------------------------- the folder, the env, the nodes

class Session:
    """The temporary folder the commands run in and the environment `export` lines set."""

    def __init__(self, folder):
        self.folder = folder
        self.env = {}
        for name in LINKED:
            (folder / name).symlink_to(REPO / name)

    def environ(self, domain=None):
        env = dict(os.environ)
        env.update(self.env)
        env.update({"RUST_LOG": "warn,rustdds=error", "PYTHONUNBUFFERED": "1"})
        if domain is not None:
            env["ROS_DOMAIN_ID"] = str(domain)
        return env


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    return Session(tmp_path_factory.mktemp("readme"))


def run(session, argv, cwd=None, timeout=120):
    out = subprocess.run(argv, cwd=cwd or session.folder, env=session.environ(), capture_output=True, text=True,
                         timeout=timeout)
    return out


class Started:
    """A process whose output is collected into a file, read while it runs."""

    def __init__(self, session, argv, cwd, domain, name):
        self.domain = domain
        self.log = session.folder / f"{name}.log"
        self.file = self.log.open("w")
        self.proc = subprocess.Popen(argv, cwd=cwd, env=session.environ(domain), stdout=self.file,
                                     stderr=subprocess.STDOUT, text=True, start_new_session=True)

    def output(self):
        return self.log.read_text(errors="replace")

    def wait_for(self, pred, timeout, what):
        deadline = time.monotonic() + timeout
        while not pred(self.output()):
            if self.proc.poll() is not None:
                raise AssertionError(f"{what}: exited {self.proc.returncode} first:\n{self.output()}")
            if time.monotonic() > deadline:
                raise AssertionError(f"{what}: not within {timeout} s:\n{self.output()}")
            time.sleep(0.05)

    def interrupt(self, timeout=10.0):
        """SIGINT (Ctrl-C) to the process group, as a terminal sends it; the exit code."""
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
        try:
            code = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
            raise AssertionError(f"no exit {timeout} s after SIGINT:\n{self.output()}")
        finally:
            self.file.close()
        return code


def scenario_of(argv):
    """The scenario file of a `vessel-sim [run|check|batch] [SCENARIO]` argv (None: default)."""
    rest = argv[1:]
    if rest and rest[0] in ("run", "check", "batch"):
        rest = rest[1:]
    if rest and not rest[0].startswith("-") and rest[0] != "default":
        return rest[0]
    return None


def vessel_names(session, scenario):
    """The names a node's banner must show: each vessel's (a fleet's vessel names)."""
    path = session.folder / scenario if scenario else REPO / "config" / "scenarios" / "default.yaml"
    doc = yaml.safe_load(path.read_text())
    if "vessels" in doc:
        return [v["name"] for v in doc["vessels"]]
    vessel = doc["vessel"]
    return [vessel if isinstance(vessel, str) else vessel["name"]]


def namespace_arg(argv):
    for a, b in zip(argv, argv[1:]):
        if a == "-r" and b.startswith("__ns:="):
            return b.split(":=", 1)[1]
    return None


def option(argv, name):
    return argv[argv.index(name) + 1] if name in argv else None


def start_node(session, cmd, name):
    argv = cmd.chain[0]
    cwd = REPO if argv[0] == "cargo" else session.folder
    node_argv = argv[3:] if argv[0] == "cargo" else argv  # `cargo run --release ARGS`: the node's ARGS
    expect = vessel_names(session, scenario_of(["vessel-sim", *node_argv[1:]] if argv[0] == "cargo" else node_argv))
    ns = namespace_arg(node_argv)
    if ns:
        expect.append(ns)
    node = Started(session, argv, cwd, next_domain(), name)
    if argv[0] == "cargo":  # cargo builds first when a source changed since the last build
        node.wait_for(lambda out: "Running `" in out, 900, f"{cmd}: cargo starting the binary")
    node.wait_for(lambda out: all(e in out for e in expect), 10, f"{cmd}: the banner naming {expect}")
    return node, node_argv


# ---------------------------------------------------------------- handlers

def handle_node(session, cmd):
    node, node_argv = start_node(session, cmd, f"node-{cmd.line}")
    time.sleep(1.0)
    assert node.proc.poll() is None, f"{cmd}: stopped within a second:\n{node.output()}"
    code = node.interrupt()
    assert code == 0, f"{cmd}: exit {code} on SIGINT:\n{node.output()}"
    record = option(node_argv, "--record")
    if record:
        data = (session.folder / record).read_bytes()
        assert data[:8] == MCAP_MAGIC and data[-8:] == MCAP_MAGIC, f"{cmd}: {record} is not a complete MCAP file"


def handle_check(session, cmd):
    argv = cmd.chain[0]
    out = run(session, argv)
    assert out.returncode == 0, f"{cmd}: exit {out.returncode}\n{out.stderr}"
    for name in vessel_names(session, scenario_of(argv)):
        assert name in out.stdout, f"{cmd}: {name} not in\n{out.stdout}"


def handle_batch(session, cmd):
    argv = cmd.chain[0]
    out = run(session, argv)
    assert out.returncode == 0, f"{cmd}: exit {out.returncode}\n{out.stderr}"
    target = option(argv, "--out")
    assert target, f"{cmd}: a README batch command names its output"
    names = vessel_names(session, scenario_of(argv))
    doc = yaml.safe_load((session.folder / scenario_of(argv)).read_text()) if scenario_of(argv) else {}
    path = session.folder / target
    files = [path.with_suffix(f".{n}{path.suffix}") for n in names] if "vessels" in doc else [path]
    for f in files:
        data = f.read_bytes()
        if f.suffix == ".csv":
            assert data.startswith(b"t,N,E,D,phi,theta,psi,"), f"{cmd}: {f.name} header {data[:40]!r}"
        elif f.suffix == ".npy":
            assert data.startswith(NPY_MAGIC), f"{cmd}: {f.name} is not a .npy file"
        elif f.suffix == ".mcap":
            assert data[:8] == MCAP_MAGIC and data[-8:] == MCAP_MAGIC, f"{cmd}: {f.name} is not a complete MCAP"
        else:
            raise AssertionError(f"{cmd}: unknown output {f.name}")


SHARD = "1/24"


def handle_sweep(session, cmd):
    argv = cmd.chain[0]
    spec = yaml.safe_load((session.folder / argv[2]).read_text())
    out = run(session, [*argv, "--shard", SHARD, "--quiet"], timeout=300)
    assert out.returncode == 0, f"{cmd} --shard {SHARD}: exit {out.returncode}\n{out.stderr}"
    folder = session.folder / (option(argv, "--out") or f"{pathlib.Path(argv[2]).stem}-runs")
    rows = (folder / "summary-1-of-24.csv").read_text().strip().split("\n")
    header, rows = rows[0].split(","), [r.split(",") for r in rows[1:]]
    total = int(rows[0][header.index("runs")])
    assert len(rows) == len(range(0, total, 24)), f"{cmd}: {len(rows)} rows in the first of 24 shards of {total} runs"
    assert {r[header.index("status")] for r in rows} == {"ok"}, rows
    assert set(spec["metrics"]) <= set(header), header


def handle_vessel(session, cmd):
    argv = cmd.chain[0]
    out = run(session, argv)
    assert out.returncode == 0, f"{cmd}: exit {out.returncode}\n{out.stderr}"
    written = session.folder / option(argv, "--out")
    scenario = session.folder / f"uses-{written.stem}.yaml"
    scenario.write_text(f"vessel: {written.name}\n")
    checked = run(session, [str(REPO / "target" / "release" / "vessel-sim"), "check", str(scenario)])
    assert checked.returncode == 0, f"{cmd}: the vessel file it wrote does not load:\n{checked.stderr}"


def handle_plot(session, cmd):
    argv = cmd.chain[0]
    out = run(session, argv)
    assert out.returncode == 0, f"{cmd}: exit {out.returncode}\n{out.stderr}"
    folder = session.folder / (option(argv, "--out") or "plots")
    for name in PLOTS:
        assert (folder / name).read_bytes()[:8] == PNG_MAGIC, f"{cmd}: {name}"
    # The README shows a plot of its quick start as docs/figures/quickstart/NAME: one this tool writes.
    shown = re.findall(r"\]\(docs/figures/quickstart/([^)]+)\)", README.read_text())
    assert set(shown) <= set(PLOTS), f"{cmd}: the README shows {shown}, the tool writes {PLOTS}"
    for name in shown:
        assert (REPO / "docs" / "figures" / "quickstart" / name).read_bytes()[:8] == PNG_MAGIC, name


LINE = re.compile(r"^t = +([-\d.]+) s +north +([-\d.]+) m +east +([-\d.]+) m +heading +([-\d.]+) deg +"
                  r"surge +([-\d.]+) m/s +real-time factor (\S+)$", re.M)


def odometry_lines(out):
    return [(float(t), float(n), float(e), float(h), float(u), rtf) for t, n, e, h, u, rtf in LINE.findall(out)]


def under_way(rows):
    """The index of the first line at more than 1 m/s (None: not yet)."""
    return next((i for i, r in enumerate(rows) if r[4] > 1.0), None)


def handle_first_run(session, cmd):
    before = [c for c in COMMANDS if c.line < cmd.line and handler_for(c) is handle_node]
    assert before, f"{cmd}: no simulator command before it in the README"
    node, _ = start_node(session, before[-1], f"node-for-{cmd.line}")
    try:
        client = Started(session, cmd.chain[0], session.folder, node.domain, f"client-{cmd.line}")
        try:
            # Five lines, and two more after the first one under way (discovery may take a while on
            # a loaded machine: the commands act from then on).
            def enough(out):
                rows = odometry_lines(out)
                i = under_way(rows)
                return len(rows) >= 5 and i is not None and len(rows) >= i + 3

            client.wait_for(enough, 60, f"{cmd}: lines of odometry, the Otter under way (> 1 m/s)")
        finally:
            code = client.interrupt()
        assert code == 0, f"{cmd}: exit {code} on SIGINT:\n{client.output()}"
    finally:
        assert node.interrupt() == 0, node.output()
    rows = odometry_lines(client.output())
    i = under_way(rows)
    turned = (rows[-1][3] - rows[i][3] + 180.0) % 360.0 - 180.0
    assert turned > 10.0, f"{cmd}: the port propeller faster, the heading must grow (turn to starboard): {rows}"
    assert any(re.fullmatch(r"\d+\.\d+", r[5]) for r in rows), f"{cmd}: no real-time factor from /diagnostics: {rows}"


def handle_export(session, cmd):
    (assignment,) = cmd.chain[0][1:]
    key, value = assignment.split("=", 1)
    session.env[key] = value


def handle_build(session, cmd):
    out = run(session, cmd.chain[0], cwd=REPO, timeout=900)
    assert out.returncode == 0, f"{cmd}: exit {out.returncode}\n{out.stderr[-2000:]}"
    assert (REPO / "target" / "release" / "vessel-sim").is_file()


def handle_suite(session, cmd):
    out = run(session, ["bash", "-n", cmd.chain[0][1]], cwd=REPO)
    assert out.returncode == 0, out.stderr


# Run in a venv's own interpreter: the versions of the named distributions, the closure of what
# installing them installs (extras and markers evaluated), and which distributions provide each
# top-level module.
PROBE = r"""
import json, sys
from importlib import metadata
from packaging.requirements import Requirement

def norm(name):
    return name.lower().replace("_", "-").replace(".", "-")

names = json.loads(sys.argv[1])
versions = {}
for n in names:
    try:
        versions[n] = metadata.version(Requirement(n).name)
    except metadata.PackageNotFoundError:
        versions[n] = None
closure, todo = set(), [(Requirement(n).name, frozenset(Requirement(n).extras)) for n in names]
seen = set()
while todo:
    name, extras = todo.pop()
    if (norm(name), extras) in seen:
        continue
    seen.add((norm(name), extras))
    closure.add(norm(name))
    try:
        requires = metadata.requires(name) or []
    except metadata.PackageNotFoundError:
        continue
    for r in requires:
        req = Requirement(r)
        if req.marker is None or any(req.marker.evaluate({"extra": e}) for e in (extras or {""})):
            todo.append((req.name, frozenset(req.extras)))
modules = {m: sorted(norm(d) for d in ds) for m, ds in metadata.packages_distributions().items()}
print(json.dumps({"versions": versions, "closure": sorted(closure), "modules": modules}))
"""


def norm(name):
    return name.lower().replace("_", "-").replace(".", "-")


def pins(path):
    """name -> version of a requirements file's `name==version` lines."""
    out = {}
    for line in path.read_text().split("\n"):
        line = line.split("#", 1)[0].strip()
        if line:
            name, version = line.split("==")
            out[norm(name)] = version
    return out


def venv_python(venv):
    if (REPO / venv / "bin" / "python").exists():
        return REPO / venv / "bin" / "python"
    assert venv == ".venv", f"{venv}: the suite makes it (tests/run_all.sh)"
    return pathlib.Path(sys.prefix) / "bin" / "python"  # the venv this suite runs in


def probe(venv, names):
    out = subprocess.run([str(venv_python(venv)), "-c", PROBE, json.dumps(names)], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def ros_imports():
    """The top-level modules every Python file of examples/ imports."""
    found = set()
    for f in (REPO / "examples").rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found.add(node.module.split(".")[0])
            elif isinstance(node, ast.Import):
                found.update(a.name.split(".")[0] for a in node.names)
    return found


def handle_pip(session, cmd):
    (make, install) = cmd.chain
    assert make[:3] == ["python3", "-m", "venv"] and len(make) == 4, cmd
    venv = make[3]
    assert install[:2] == [f"{venv}/bin/pip", "install"], cmd
    args = install[2:]
    if args[0] == "-r":
        (_, listed) = args
        wanted = pins(REPO / listed)
        got = probe(venv, sorted(wanted))["versions"]
        assert {n: got[n] for n in wanted} == wanted, f"{cmd}: {venv} does not hold what {listed} pins"
        return
    # The rclpy line: each package on PyPI as the suite pins it, and installed in that venv.
    distro = re.fullmatch(r"\.venv-(\w+)", venv).group(1)
    pinned = pins(REPO / "tests" / "rclpy" / f"requirements-{distro}.txt")
    names = [norm(a.split("[")[0]) for a in args]
    assert all(a.startswith(f"ros-{distro}-") for a in names), args
    assert not set(names) - set(pinned), f"{cmd}: not in tests/rclpy/requirements-{distro}.txt: {set(names) - set(pinned)}"
    info = probe(venv, args)
    assert all(info["versions"][a] == pinned[n] for a, n in zip(args, names)), info["versions"]
    closure, modules = set(info["closure"]), info["modules"]

    def provided(module):
        return bool(set(modules.get(module, ())) & closure)

    # The RMW the README exports comes with the line (rclpy's extra).
    assert any("rmw-fastrtps-cpp" in d for d in closure), f"{cmd}: installs no rmw_fastrtps_cpp"
    # Every ROS package an example imports (a module a ros-* wheel of this venv provides).
    ros = {m for m in ros_imports() if any(d.startswith("ros-") for d in modules.get(m, ()))}
    assert {"rclpy", "nav_msgs", "diagnostic_msgs"} <= ros, ros
    missing = sorted(m for m in ros if not provided(m))
    assert not missing, f"{cmd}: an example imports {missing}, which this line does not install"
    # Every message package of the README's topic table: installed by the line, or said to be
    # missing from PyPI.
    readme = README.read_text()
    table = [row.split("|")[2] for row in readme.split("\n") if row.startswith("| `")]
    for pkg in sorted({p for row in table for p in re.findall(r"\b(\w+_msgs)\b", row)}):
        if pkg in modules:
            assert provided(pkg), f"{cmd}: the topic table's {pkg} is in {venv} but not installed by this line"
        else:
            assert re.search(rf"{pkg} is\s+not on PyPI", readme), f"{pkg}: neither installed nor said to be missing"


def handle_help(session, cmd):
    argv = cmd.chain[0]
    out = run(session, argv)
    assert out.returncode == 0, f"{cmd}: exit {out.returncode}\n{out.stderr}"
    assert "\nUsage: vessel-sim" in out.stdout, f"{cmd}: no usage line in\n{out.stdout[:300]}"
    for command in ("run", "check", "batch", "sweep", "vessel"):
        assert command in out.stdout, f"{cmd}: the help does not name '{command}'"


HANDLERS = [
    (lambda a: a == ["target/release/vessel-sim", "--help"], handle_help),
    (lambda a: a[:3] == ["cargo", "run", "--release"], handle_node),
    (lambda a: a == ["cargo", "build", "--release"], handle_build),
    (lambda a: a == ["bash", "tests/run_all.sh"], handle_suite),
    (lambda a: a[:3] == ["python3", "-m", "venv"], handle_pip),
    (lambda a: a[0] == "export" and len(a) == 2, handle_export),
    (lambda a: a[0] == "target/release/vessel-sim" and (len(a) == 1 or a[1] == "run" or a[1].endswith(".yaml")),
     handle_node),
    (lambda a: a[:2] == ["target/release/vessel-sim", "check"], handle_check),
    (lambda a: a[:2] == ["target/release/vessel-sim", "batch"], handle_batch),
    (lambda a: a[:2] == ["target/release/vessel-sim", "sweep"] and a[2].endswith(".yaml"), handle_sweep),
    (lambda a: a[:3] == ["target/release/vessel-sim", "vessel", "clarke83"] and "--out" in a, handle_vessel),
    (lambda a: a[:2] == [".venv/bin/python", "tools/plot.py"], handle_plot),
    (lambda a: a[:2] == [".venv-jazzy/bin/python", "examples/first_run.py"], handle_first_run),
]


SHELL = re.compile(r"^(\d?>>?|<|\||\|\||&|;)")  # redirections, pipes, background, lists: no handler runs them


def handler_for(cmd):
    if any(SHELL.match(a) for part in cmd.chain for a in part):
        return None
    found = [h for match, h in HANDLERS if cmd.chain[0] and match(cmd.chain[0])]
    return found[0] if found else None


def test_the_readme_has_commands_where_the_guide_says():
    first = COMMANDS[:2]
    assert [c.chain[0] for c in first] == [["cargo", "run", "--release"], ["bash", "tests/run_all.sh"]], first


@pytest.mark.parametrize("cmd", COMMANDS, ids=[f"line{c.line}" for c in COMMANDS])
def test_readme_command(cmd, session):
    handler = handler_for(cmd)
    assert handler, f"{cmd}\n  no handler in tests/py/test_readme_commands.py knows how to run this command: add one"
    handler(session, cmd)
