"""The Otter autopilot figures of docs/testing.md over real DDS, both catalogue Otters: the control law
of examples/otter_autopilot (cyclonedds as its transport) against the simulator in lockstep
(deterministic: one seed, one trajectory) in a moderate sea (JONSWAP Hs 1.25 m) with 8 m/s
wind and a 0.4 m/s current. `otter_consistent` holds the heading to 1.17 deg RMS; PVS's
`otter`, whose double-counted payload weight pushes it ahead as it trims, to 1.38 deg."""

import math

import numpy as np
import pytest

from loop_support import otter_autopilot_loop

HEADING_DEG, SPEED_MPS = 60.0, 1.5
SETTLED_S = 45.0  # the 60 degree turn is over after ~15 s; the integrator settles by 45 s
# RMS heading error after settling, deg: (reached when written, bound).
EXPECTED = {"otter_consistent": (1.166, 1.3), "otter": (1.381, 1.6)}


def _rms_heading_error(sim, vessel):
    run = otter_autopilot_loop(sim, HEADING_DEG, SPEED_MPS, vessel=vessel)
    err_deg = np.degrees(run.extra[:, 0])
    t = run.t
    assert abs(err_deg[0]) > 50.0, "it really had to turn"
    settled = t >= SETTLED_S
    assert t[-1] > 140.0, "the whole 150 s run"
    rms = math.sqrt(np.mean(err_deg[settled] ** 2))
    mean_u = run.ned[settled, 3].mean()
    print(f"{vessel}: RMS heading error after {SETTLED_S} s = {rms:.3f} deg, max {np.abs(err_deg[settled]).max():.3f} deg, "
          f"mean surge {mean_u:.3f} m/s")
    # Speed is held too (the sea makes surge oscillate; its mean is the setpoint's).
    assert abs(mean_u - SPEED_MPS) < 0.1, mean_u
    assert run.summary.get("lockstep_timeouts") == 0, run.summary
    return rms


@pytest.fixture(scope="module")
def results():
    return {}


@pytest.mark.parametrize("vessel", list(EXPECTED))
def test_otter_autopilot_holds_the_heading_as_the_readme_says(sim, vessel, results):
    rms = _rms_heading_error(sim, vessel)
    results[vessel] = rms
    reached, bound = EXPECTED[vessel]
    assert rms < bound, f"{vessel}: RMS {rms:.3f} deg (docs/testing.md: {reached})"
    # Lockstep is deterministic: a figure far below docs/testing.md's means the run changed too.
    assert rms > 0.8 * reached, f"{vessel}: RMS {rms:.3f} deg, docs/testing.md {reached}: update docs/testing.md"
    if len(results) == 2:
        assert results["otter"] > results["otter_consistent"], "PVS's otter holds its heading worse"
