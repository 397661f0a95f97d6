"""The odometry anchor's switch on load (estimation.anchor_switch = load; docs/pushes.md "Session 10: the odometry's
anchor foot"). With anchor = reanchor the landed foot becomes the leg odometry's anchor anchor_switch_lead before the
other foot's planned lift-off (planned, the default); with load the plan still moves onto it then, but the estimator
keeps the old anchor until the landed foot carries anchor_load_on of the normal force (the F/T wrenches). Checked two
ways, the estimator's F/T decision against the plant's own contact flags (log.csv contact_left / contact_right) and
the switch times against planned's on the same run:
- instantaneous+velocity, the push out over the stance foot at 8.0 N s (`dcmwalk pushes` protocol, seed 0), whose
  landed left foot still hovers at the planned switch (6.9 mm above the floor, ground truth): with planned the anchor
  moves onto a foot the plant has off the floor, with load never; the load switch comes later; the plan moves at the
  planned tick in both (the desired DCM the same there: no reference jump of its own);
- a plain walk (2 m at 0.2 m/s): every switch is at the planned tick or later by at most anchor_load_wait_max, onto
  a foot in contact, and the plan moves as often.
Seed 0 by default; seeds 0-1 with DCMWALK_LONG_TESTS=1."""
import os

import numpy as np
import pytest

from dcmwalk import pushes
from push_runs import plain_walk, single_support_push

LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
SEEDS = [0, 1] if LONG else [0]
ARCH = "instantaneous+velocity"
LOAD = ["estimation.anchor_switch=load"]
WAIT_MAX = 0.3  # estimation.anchor_load_wait_max's default
DT = 0.01


def _switches(log, t0=0.0):
    """(tick indices, new anchor 0 left / 1 right) of the anchor switches at or after t0."""
    k = np.nonzero(np.diff(log["anchor"]) != 0)[0] + 1
    k = k[log["t"][k] >= t0]
    return k, log["anchor"][k].astype(int)


def _off_the_floor(log, k, a):
    """How many of the switches (k, a) land on a foot the plant has out of contact."""
    c = np.where(a == 0, log["contact_left"][k], log["contact_right"][k])
    return int(np.sum(c < 0.5))


def test_on_load_the_anchor_waits_for_a_hovering_landed_foot_and_the_plan_still_moves_at_the_planned_time():
    force = 8.0 / pushes.PUSH_DURATION_S
    s_p, log_p, sched = single_support_push(ARCH, "right", force, 0)
    s_l, log_l, _ = single_support_push(ARCH, "right", force, 0, LOAD)
    t0 = sched["push_time_s"]
    kp, ap = _switches(log_p, t0)
    kl, al = _switches(log_l, t0)
    # planned: the first switch after the push lands on the left foot while the plant has it off the floor
    assert ap[0] == 0 and _off_the_floor(log_p, kp[:1], ap[:1]) == 1
    # load: the same foot, later, once it is on the floor
    assert al[0] == 0 and kl[0] > kp[0]
    assert _off_the_floor(log_l, kl[:1], al[:1]) == 0
    # the runs are the same up to the planned switch, and the plan moved there in both (the same desired DCM)
    k = kp[0]
    for col in ("dcm_x_des", "dcm_y_des"):
        assert np.array_equal(log_p[col][: k + 1], log_l[col][: k + 1]), col
    assert np.array_equal(log_p["base_y_est"][:k], log_l["base_y_est"][:k])


def _plain_walk(out, extra, seed):
    s, log = plain_walk(out, ARCH, extra, seed)
    return s, np.genfromtxt(log, delimiter=",", names=True)


@pytest.mark.parametrize("seed", SEEDS)
def test_in_a_plain_walk_the_load_switch_is_never_before_the_planned_one_nor_later_than_its_wait_and_lands_on_the_floor(
        tmp_path, seed):
    s_p, log_p = _plain_walk(tmp_path / "planned", [], seed)
    s_l, log_l = _plain_walk(tmp_path / "load", LOAD, seed)
    assert not s_p["fell"] and not s_l["fell"]
    assert s_l["reanchors"] == s_p["reanchors"] > 10
    kp, ap = _switches(log_p)
    kl, al = _switches(log_l)
    assert len(kl) == len(kp) and np.array_equal(al, ap)
    delay = log_l["t"][kl] - log_p["t"][kp]
    assert np.all(delay >= -1e-9) and np.all(delay <= WAIT_MAX + DT + 1e-9), delay
    assert _off_the_floor(log_l, kl, al) == 0
