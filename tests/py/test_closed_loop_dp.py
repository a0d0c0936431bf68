"""Closed loop over real DDS: the supply vessel's DP (PID + measured-wind feed-forward, the
control law of examples/supply_dp with cyclonedds as its transport) against the simulator in
lockstep, in JONSWAP Hs 2.5 m, 10 m/s wind and a 0.5 m/s current."""

import math

import numpy as np

from loop_support import supply_dp_loop

SETTLED_S = 120.0  # the integrators take up the mean current, wind and drift loads


def test_supply_vessel_holds_position_and_heading_in_dp(sim):
    run = supply_dp_loop(sim, setpoint=(0.0, 0.0, 0.0))
    t = run.t
    dist = np.hypot(run.ned[:, 0], run.ned[:, 1])
    settled = t >= SETTLED_S
    psi_err = np.degrees(np.abs((run.ned[:, 2] + math.pi) % (2 * math.pi) - math.pi))
    print(f"supply DP: max position error after {SETTLED_S} s = {dist[settled].max():.3f} m "
          f"(RMS {math.sqrt(np.mean(dist[settled] ** 2)):.3f} m, whole run max {dist.max():.3f} m), "
          f"max heading error {psi_err[settled].max():.3f} deg, mean |wind| {np.abs(run.extra[:, 2]).mean():.0f} N")
    # The environment does push: the measured wind load is real, the vessel moved.
    assert np.abs(run.extra[settled, 2]).mean() > 1e4
    assert dist.max() > 0.05
    assert dist[settled].max() < 2.0
    assert psi_err[settled].max() < 2.0
    assert run.summary.get("lockstep_timeouts") == 0, run.summary
