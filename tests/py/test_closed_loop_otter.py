"""Closed loop over real DDS: the Otter's heading-and-speed autopilot (the control law of
examples/otter_autopilot, with cyclonedds as its transport) against the simulator in lockstep,
in a moderate sea (JONSWAP Hs 1.25 m) with 8 m/s wind and a 0.4 m/s current."""

import math

import numpy as np

from loop_support import otter_autopilot_loop

HEADING_DEG, SPEED_MPS = 60.0, 1.5
SETTLED_S = 45.0  # the 60 degree turn is over after ~15 s; the integrator settles by 45 s


def test_otter_turns_to_and_holds_the_commanded_heading(sim):
    run = otter_autopilot_loop(sim, HEADING_DEG, SPEED_MPS)
    err_deg = np.degrees(run.extra[:, 0])
    t = run.t
    assert abs(err_deg[0]) > 50.0  # it really had to turn
    settled = t >= SETTLED_S
    rms = math.sqrt(np.mean(err_deg[settled] ** 2))
    print(f"otter: RMS heading error after {SETTLED_S} s = {rms:.3f} deg, max {np.abs(err_deg[settled]).max():.3f} deg, "
          f"mean surge {run.ned[settled, 3].mean():.3f} m/s over {t[settled][-1] - SETTLED_S:.0f} s")
    assert rms < 2.0
    # Speed is held too (the sea makes surge oscillate; its mean is the setpoint's).
    assert abs(run.ned[settled, 3].mean() - SPEED_MPS) < 0.1
    # Every tick was answered: no lockstep timeouts, none dropped.
    assert run.summary.get("lockstep_timeouts") == 0, run.summary
    assert np.all(np.diff(t) > 0)
