"""Closed loop over real DDS: the supply vessel's DP (PID + measured-wind feed-forward, the
control law of examples/supply_dp with cyclonedds as its transport) against the simulator in
lockstep, in JONSWAP Hs 2.5 m, 10 m/s wind and a 0.5 m/s current, with and without the wind
feed-forward. (The example node itself holding position: tests/rclpy/test_rclpy_examples.py.)"""

import numpy as np

from loop_support import supply_dp_loop
from supply_dp.control_law import DpTuning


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
