"""Closed loop over real DDS: the supply vessel's DP (PID + measured-wind feed-forward, the
control law of examples/supply_dp with cyclonedds as its transport) against the simulator in
lockstep, in JONSWAP Hs 2.5 m, 10 m/s wind and a 0.5 m/s current."""

import math

import numpy as np

from loop_support import supply_dp_loop
from supply_dp.control_law import DpTuning

SETTLED_S = 120.0  # the integrators take up the mean current, wind and drift loads


def test_supply_vessel_holds_position_and_heading_in_dp(sim):
    run = supply_dp_loop(sim, setpoint=(0.0, 0.0, 0.0))
    t = run.t
    dist = np.hypot(run.ned[:, 0], run.ned[:, 1])
    settled = t >= SETTLED_S
    psi_err = np.degrees(np.abs((run.ned[:, 2] + math.pi) % (2 * math.pi) - math.pi))
    print(f"supply DP: max position error after {SETTLED_S} s = {dist[settled].max():.3f} m "
          f"(RMS {math.sqrt(np.mean(dist[settled] ** 2)):.3f} m, whole run max {dist.max():.3f} m), "
          f"max heading error {psi_err[settled].max():.3f} deg, mean |wind Y| {np.abs(run.extra[:, 2]).mean():.0f} N")
    # The environment does push: the measured wind load is real, the vessel moved.
    assert np.abs(run.extra[settled, 2]).mean() > 1e4
    assert dist.max() > 0.05
    assert dist[settled].max() < 2.0
    assert psi_err[settled].max() < 2.0
    assert run.summary.get("lockstep_timeouts") == 0, run.summary


def _low_frequency_excursion(run, window_s=30.0):
    """Distance from the setpoint of the 30 s moving average: the wave-frequency motion,
    which no DP fights, taken out."""
    k = int(round(window_s / (run.t[1] - run.t[0])))
    lp = [np.convolve(run.ned[:, i], np.ones(k) / k, mode="same") for i in (0, 1)]
    return np.hypot(*lp)


def test_wind_feed_forward_reduces_the_excursion_after_a_wind_step(sim):
    # The wind doubles and veers (10 -> 20 m/s, from 30 to 60 deg) at 450 s. Same seed, same
    # waves: the two runs differ only by the feed-forward of the measured wind (wrench/wind,
    # FLU -> FRD), so a wrong sign or frame would make the run with it worse, not better.
    event = "  - at_s: 450\n    wind: {speed_mps: 20.0, direction_from_deg: 60.0}\n"
    runs = {ff: supply_dp_loop(sim, tuning=DpTuning(wind_feed_forward=ff), timeline=event, duration_s=700)
            for ff in (True, False)}
    after = {ff: (r.t > 450.0) & (r.t < 650.0) for ff, r in runs.items()}
    lf = {ff: _low_frequency_excursion(r)[after[ff]].max() for ff, r in runs.items()}
    wind_x = np.abs(runs[True].extra[after[True], 1]).mean()
    print(f"wind step: low-frequency excursion {lf[True]:.3f} m with feed-forward, {lf[False]:.3f} m without "
          f"(mean |wind X| after the step {wind_x:.0f} N)")
    assert np.abs(runs[True].extra[runs[True].t < 440.0, 1]).mean() < 0.5 * wind_x  # the step happened
    assert lf[True] < 0.8 * lf[False]
    assert np.hypot(runs[True].ned[after[True], 0], runs[True].ned[after[True], 1]).max() < 2.0
