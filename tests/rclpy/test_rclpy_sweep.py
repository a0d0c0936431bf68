"""`vessel-sim sweep` closed loop: the Otter autopilot (examples/otter_autopilot/node.py, real
rclpy) against the node in lockstep over 5 seeds x 3 sea states, three pairs at a time, each
pair on a DDS domain of its own; one run's controller exits 1 on purpose, and a second sweep's
controller never answers (a timeout). The summary: every run present, the failures reported
as such, the metrics of the others finite and physical; a rerun of one row gives the same
CSV to the last byte (lockstep is deterministic); no process of a run outlives the sweep."""
import csv
import math
import os
import pathlib
import subprocess
import sys
import time

from conftest import REPO, SCENARIOS, _child_env, next_domain, sim_binary

FAILING_RUN = 7
MCAP_MAGIC = b"\x89MCAP0\r\n"
CONTROLLER = (
    'if [ "$VESSEL_SIM_RUN" = {fail} ]; then echo "deliberate failure in run $VESSEL_SIM_RUN" >&2; exit 1; fi; '
    "exec {python} examples/otter_autopilot/node.py --ros-args -r __ns:=/otter "
    "-p heading_deg:=60.0 -p speed_mps:=1.5 -p use_sim_time:=true"
)

SWEEP = """
scenario: {scenario}
duration_s: 25
bag: true
seeds: 5
axes:
  environment.waves.hs_m: [0.5, 1.25, 2.0]
metrics:
  rms_heading_error_deg: {{rms: "deg(wrap(psi - rad(60)))", from_s: 15}}
  mean_surge_mps: {{mean: u, from_s: 15}}
  max_abs_roll_deg: {{max_abs: "deg(phi)"}}
  distance_m: {{final: "sqrt(N^2 + E^2)"}}
closed_loop:
  controller: '{controller}'
  timeout_s: 90
  domain_ids: {domains}
"""


def sweep(path, *args, timeout=600):
    return subprocess.run([str(sim_binary()), "sweep", str(path), *args], cwd=REPO, env=_child_env(0),
                          capture_output=True, text=True, timeout=timeout)


def table(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def processes_with(marker):
    found = []
    for p in pathlib.Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if marker in (p / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace"):
                    found.append(int(p.name))
            except OSError:
                pass
    return found


def test_closed_loop_sweep_of_the_otter_autopilot(tmp_path):
    domains = [next_domain() for _ in range(3)]
    file = tmp_path / "sweep.yaml"
    controller = CONTROLLER.format(fail=FAILING_RUN, python=sys.executable)
    file.write_text(SWEEP.format(scenario=SCENARIOS / "otter_autopilot.yaml", controller=controller,
                                 domains=domains))
    out = tmp_path / "out"
    started = time.monotonic()
    done = sweep(file, "--out", str(out), "--jobs", "3")
    wall = time.monotonic() - started
    # A failed run makes the sweep's exit status 1 (--allow-failures: 0).
    assert done.returncode == 1, done.stderr
    assert "15/15 runs done (1 failed)" in done.stderr, done.stderr
    assert "1 of 15 runs not ok (1 failed, 0 timed out)" in done.stderr, done.stderr
    rows = table(out / "summary.csv")
    print(f"closed-loop sweep: 15 runs in {wall:.1f} s")
    assert [int(r["run"]) for r in rows] == list(range(15))
    # Row-major: the sea state the slower axis, the seeds the faster.
    assert [(r["environment.waves.hs_m"], r["seed"]) for r in rows[:6]] == [
        ("0.5", "1"), ("0.5", "2"), ("0.5", "3"), ("0.5", "4"), ("0.5", "5"), ("1.25", "1")]
    metrics = ["rms_heading_error_deg", "mean_surge_mps", "max_abs_roll_deg", "distance_m"]
    for r in rows:
        if int(r["run"]) == FAILING_RUN:
            assert r["status"] == "failed", r
            assert "controller ended with exit code 1" in r["detail"], r
            assert "deliberate failure in run 7" in r["detail"], r
            assert all(math.isnan(float(r[m])) for m in metrics), r
            continue
        assert r["status"] == "ok", r
        assert r["detail"] == "lockstep_timeouts=0", r
        values = {m: float(r[m]) for m in metrics}
        assert all(math.isfinite(v) for v in values.values()), r
        # The autopilot holds 60 deg and 1.5 m/s (tests/rclpy/test_rclpy_examples.py: 1.15 deg
        # RMS in Hs 1.25 m after 45 s; here after 15 s and up to Hs 2 m).
        assert values["rms_heading_error_deg"] < 5.0, r
        assert abs(values["mean_surge_mps"] - 1.5) < 0.3, r
        assert 15.0 < values["distance_m"] < 40.0, r
        # 25 s at 100 Hz, every tick and t = 0.
        lines = (out / f"run-{int(r['run']):06d}.csv").read_text().count("\n")
        assert lines == 1 + 2501, (r["run"], lines)
        # The node's own bag of the run (--record), complete: MCAP's magic at both ends.
        bag = (out / f"run-{int(r['run']):06d}.mcap").read_bytes()
        assert bag[:8] == MCAP_MAGIC and bag[-8:] == MCAP_MAGIC, r["run"]
    # A higher sea rolls the craft more (mean over the seeds).
    roll = {}
    for r in rows:
        if r["status"] == "ok":
            roll.setdefault(r["environment.waves.hs_m"], []).append(float(r["max_abs_roll_deg"]))
    means = [sum(v) / len(v) for _, v in sorted(roll.items(), key=lambda kv: float(kv[0]))]
    assert means[0] < means[1] < means[2], roll

    # Rerun one row: lockstep gives the same CSV to the last byte.
    again = tmp_path / "again"
    rerun = sweep(file, "--out", str(again), "--run", "4", "--quiet")
    assert rerun.returncode == 0, rerun.stderr
    assert rerun.stderr == ""
    assert (again / "run-000004.csv").read_bytes() == (out / "run-000004.csv").read_bytes()
    assert table(again / "summary.csv")[0] == rows[4]


def test_a_controller_that_never_answers_times_out_and_is_killed(tmp_path):
    marker = f"sleep {100000 + os.getpid() % 50000}"
    file = tmp_path / "hang.yaml"
    file.write_text(SWEEP.format(scenario=SCENARIOS / "otter_autopilot.yaml",
                                 controller=f"{marker}; true", domains=[next_domain()])
                    .replace("seeds: 5", "seeds: 1").replace("[0.5, 1.25, 2.0]", "[1.25]")
                    .replace("timeout_s: 90", "timeout_s: 4"))
    started = time.monotonic()
    done = sweep(file, "--out", str(tmp_path / "out"), "--quiet")
    # A timeout is not ok: exit 1, and one line says so even with --quiet.
    assert done.returncode == 1, done.stderr
    assert "1 of 1 runs not ok (0 failed, 1 timed out)" in done.stderr, done.stderr
    (r,) = table(tmp_path / "out" / "summary.csv")
    assert r["status"] == "timeout", r
    assert "outlived 4 s" in r["detail"], r
    # SIGINT to the shell's group, then SIGKILL: the sleep inside the shell is gone too.
    assert time.monotonic() - started < 4 + 2 * 3 + 5
    assert processes_with(marker) == []
    assert processes_with(str(tmp_path / "out" / "run-000000.yaml")) == []


def test_sigint_stops_the_running_closed_loop_runs_and_a_resume_runs_them_again(tmp_path):
    """SIGINT to a closed-loop sweep while its runs wait for their controller: both processes
    of each run stopped (their groups), no row written for them (a resume runs them again),
    exit 130 and the command that resumes."""
    marker = f"sleep {150000 + os.getpid() % 50000}"
    file = tmp_path / "wait.yaml"
    file.write_text(SWEEP.format(scenario=SCENARIOS / "otter_autopilot.yaml",
                                 controller=f"{marker}; true", domains=[next_domain(), next_domain()])
                    .replace("seeds: 5", "seeds: 2").replace("[0.5, 1.25, 2.0]", "[1.25]")
                    .replace("timeout_s: 90", "timeout_s: 60"))
    out = tmp_path / "out"
    cmd = [str(sim_binary()), "sweep", str(file), "--out", str(out), "--jobs", "2"]
    p = subprocess.Popen(cmd, cwd=REPO, env=_child_env(0), stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while len(processes_with(marker)) < 2 or len(processes_with(str(out / "run-00000"))) < 2:
        assert time.monotonic() < deadline, "the runs did not start"
        assert p.poll() is None
        time.sleep(0.05)
    started = time.monotonic()
    p.send_signal(2)
    _, err = p.communicate(timeout=30)
    # SIGINT to each group, up to 3 s, then SIGKILL: well within 10 s.
    assert time.monotonic() - started < 10, err
    assert p.returncode == 130, err
    assert "stopped by SIGINT: 0 of 2 runs done" in err, err
    assert "2 running run(s) stopped part-way" in err, err
    assert f"--resume {out}" in err, err
    assert processes_with(marker) == []
    assert processes_with(str(out / "run-00000")) == []
    assert not (out / "summary.csv").exists()
    assert (out / "progress.csv").read_text().count("\n") == 2, "no row for a stopped run"
