"""Closed loop over real DDS: the REMUS 100's depth-and-heading autopilot (the control law of
examples/remus_autopilot, cyclonedds as its transport) steering with the tail rudder and stern
planes on `fins/cmd`, in lockstep, from 10 m heading North to 15 m heading East in a 0.2 m/s
current."""

import math

import numpy as np

from loop_support import remus_autopilot_loop

DEPTH_M, HEADING_DEG = 15.0, 90.0
SETTLED_S = 60.0


def test_remus_dives_turns_and_holds_depth_and_heading_with_its_fins(sim):
    run = remus_autopilot_loop(sim, DEPTH_M, HEADING_DEG)
    t, extra, fins = run.t, run.extra, run.command
    head_err = np.degrees(extra[:, 0])
    depth = extra[:, 2]
    assert abs(head_err[0]) > 80.0 and abs(depth[0] - 10.0) < 0.1, "it had to turn and dive"
    settled = t >= SETTLED_S
    rms_head = math.sqrt(np.mean(head_err[settled] ** 2))
    rms_depth = math.sqrt(np.mean((depth[settled] - DEPTH_M) ** 2))
    print(f"remus: after {SETTLED_S} s RMS heading error {rms_head:.2e} deg, RMS depth error {rms_depth:.4f} m; "
          f"max |rudder| {np.degrees(np.abs(fins[:, 0]).max()):.1f} deg, max |planes| {np.degrees(np.abs(fins[:, 1]).max()):.1f} deg, "
          f"max |pitch| {np.degrees(np.abs(extra[:, 3]).max()):.1f} deg")
    overshoot = depth.max() - DEPTH_M
    print(f"remus: depth overshoot {overshoot:.3f} m")
    # Lockstep is deterministic (one seed, one trajectory): the bounds sit just above what is
    # reached (3.8e-5 deg, 0.0171 m, 0.5 m), with room for a changed environment draw.
    assert rms_head < 1e-3
    assert rms_depth < 0.025
    assert 0.0 < overshoot < 0.7, overshoot
    # The fins did the steering: both were used, within their 15 deg limit.
    assert np.degrees(np.abs(fins[:, 0]).max()) > 5.0 and np.degrees(np.abs(fins[:, 1]).max()) > 2.0
    assert np.abs(fins).max() <= math.radians(15.0) + 1e-12
    assert run.summary.get("lockstep_timeouts") == 0, run.summary
