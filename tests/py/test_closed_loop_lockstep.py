"""Lockstep with a controller in the loop: faster than real time, and deterministic (the same
seed gives the same odometry, bit for bit; another seed does not)."""

import numpy as np

from loop_support import otter_autopilot_loop

DURATION_S = 60


def test_lockstep_is_fast_and_reproducible(sim):
    a = otter_autopilot_loop(sim, seed=7, duration_s=DURATION_S)
    b = otter_autopilot_loop(sim, seed=7, duration_s=DURATION_S)
    c = otter_autopilot_loop(sim, seed=8, duration_s=DURATION_S)
    for r in (a, b, c):
        print(f"lockstep: {r.t.size} ticks answered, {r.t[-1] - r.t[0]:.2f} s simulated in {r.wall_s:.3f} s wall: "
              f"{r.speed_up:.1f}x real time (node's own figure {r.summary.get('real_time_factor')})")
        assert r.speed_up >= 20.0
        assert r.summary.get("lockstep_timeouts") == 0, r.summary
    assert a.t.size == b.t.size and np.array_equal(a.t, b.t)
    assert np.array_equal(a.odom, b.odom)  # identical, not merely close
    assert np.array_equal(a.command, b.command)
    # The sea is random: another seed is another run (so the equality above means something).
    assert a.t.size == c.t.size and not np.array_equal(a.odom, c.odom)
