"""Step timing (step_timing.*, simplified/liftoff_timing.hpp): in double support the next lift-off waits while the
measured DCM is not capturable by the next stance foot, and the plan is regenerated from its own state, so no
reference jumps. Closed loop, the `dcmwalk pushes` protocol (docs/pushes.md)."""
import numpy as np

from test_pushes import _walking_run


def _double_supports(d, t0):
    """[(start, duration)] of the double supports that start after t0 and end before the log does [s]."""
    ph, t = d["phase"], d["t"]
    out, i = [], 0
    while i < len(t):
        if ph[i] == 0 and t[i] > t0:
            j = i
            while j < len(t) and ph[j] == 0:
                j += 1
            if j < len(t):
                out.append((t[i], t[j] - t[i]))
            i = j
        else:
            i += 1
    return out


def test_the_liftoff_is_delayed_while_the_dcm_is_not_capturable_and_no_reference_jumps(tmp_path):
    """7.5 N s to the left in double support (instantaneous+position with step adjustment off, as it was until iCub's
    robot file turned its outward steps on in session 8; seed 0; ground truth):
    without step timing the right foot lifts as planned during the push, the next double support ends with the DCM
    10 cm left of the plan and the robot falls at 7.22 s; with it the push's double support waits 0.28 s (7 delays,
    the push is over before the right foot lifts), the next one ends with the DCM 1 cm off the plan, and the robot
    walks on. Cross-checked two ways: the controller's count of delays against the double-support durations in the log,
    and the run without the switch (every double support as planned). Without the lateral hip strategy
    (wholebody.angular_momentum_dcm_lateral_gain, session 8), with which the robot walks on without step timing too:
    the switch alone is checked."""
    dt, step = 0.01, 0.04
    runs = {}
    for on in (True, False):
        runs[on] = _walking_run("instantaneous+position", "double_support", "left", 7.5, 0, tmp_path / str(on),
                                [f"step_timing.enabled={str(on).lower()}", f"step_timing.delay_step={step}",
                                 "wholebody.angular_momentum_dcm_lateral_gain=0", "step_adjustment.enabled=false"])
    (s_on, d_on, t_push), (s_off, d_off, _) = runs[True], runs[False]
    assert not s_on["fell"] and s_off["fell"], (s_on["fall_reason"], s_off["fall_reason"])
    assert s_on["liftoff_delays"] >= 1 and s_off["liftoff_delays"] == 0
    planned = [dur for _, dur in _double_supports(d_off, t_push - 0.1)]
    assert planned and max(planned) - min(planned) < dt / 2, planned  # as planned: no double support longer
    ds = _double_supports(d_on, t_push - 0.1)
    extra = [dur - planned[0] for _, dur in ds]
    assert abs(sum(extra) - s_on["liftoff_delays"] * step) < dt / 2 * len(ds), (ds, s_on["liftoff_delays"])
    # No reference jumps through the extended double supports (per tick: DCM 5 mm, CoM 3 mm, ZMP 2 cm; a plan
    # restarted on the measured DCM would jump by the centimetres the DCM is off the plan); the feet refs stay where
    # they are (up to a re-anchoring on the landed foot, estimation.anchor: below 1 mm).
    for t0, dur in ds:
        if dur < planned[0] + dt / 2:
            continue
        m = (d_on["t"] >= t0 - dt) & (d_on["t"] <= t0 + dur)
        for c, bound in (("dcm_x_des", 0.005), ("dcm_y_des", 0.005), ("com_x_des", 0.003), ("com_y_des", 0.003),
                         ("zmp_x_ref", 0.02), ("zmp_y_ref", 0.02)):
            assert np.abs(np.diff(d_on[c][m])).max() < bound, (c, t0)
        inner = (d_on["t"] > t0) & (d_on["t"] < t0 + dur - dt)
        for c in ("lfoot_x_des", "lfoot_y_des", "lfoot_z_des", "rfoot_x_des", "rfoot_y_des", "rfoot_z_des"):
            assert np.ptp(d_on[c][inner]) < 1e-3, (c, t0)


def test_a_dcm_just_beyond_the_double_support_polygons_front_edge_still_waits_with_a_negative_dcm_margin():
    """iCub's instantaneous+position runs step_timing.dcm_margin -0.02 (session 9, robot file): walking forward, the
    DCM sits on the double-support polygon's front diagonal edge. 7.5 N s out over the stance foot in single support
    (the pushes protocol, seed 0): with margin 0 the DCM is 1 mm beyond that edge at the planned lift-off, the wait
    stops after 2 delays and the right foot lifts at 5.68 s with the DCM 5.5 cm right of the left sole's inner edge,
    and the robot falls; with -0.02 it lifts at 5.88 s (7 delays), the DCM 0.3 cm short of that edge, and walks.
    Checked two ways: the fall detector, and the log's first right-foot lift-off after the push (later, and with the
    true DCM nearer the left sole)."""
    from dcmwalk import pushes
    from push_runs import single_support_push
    force = 7.5 / pushes.PUSH_DURATION_S
    on, log_on, sched = single_support_push("instantaneous+position", "right", force, 0)
    off, log_off, _ = single_support_push("instantaneous+position", "right", force, 0, ["step_timing.dcm_margin=0"])
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]

    def liftoff(log):  # the first right-foot swing (phase 1) after the push, and the true DCM's y there
        t = log["t"]
        i = int(np.argmax((t > sched["push_time_s"]) & (log["phase"] == 1)))
        xi = log["com_y_true"] + np.gradient(log["com_y_true"], t) / 4.30
        return t[i], xi[i], log["lfoot_y_true"][i]

    t_on, xi_on, l_on = liftoff(log_on)
    t_off, xi_off, l_off = liftoff(log_off)
    assert t_on > t_off + 0.1  # waited longer
    assert (l_on - 0.036) - xi_on < (l_off - 0.036) - xi_off - 0.03  # the DCM nearer the left sole's inner edge
