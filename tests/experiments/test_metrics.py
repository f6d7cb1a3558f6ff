"""Pins for the episode metrics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taunav.errors import InputError
from taunav.experiments.metrics import (
    BLOCKED_WINDOW_S,
    EpisodeMetrics,
    Outcome,
    arc_position_m,
    distance_to_polyline_m,
    episode_outcome,
    mode_fractions,
    path_length_m,
)
from taunav.experiments.suite import WorldSummary, format_table, summarise


def test_path_length_of_a_right_angle() -> None:
    # (0,0) -> (3,0) -> (3,4): 3 m then 4 m
    assert path_length_m(np.array([[0, 0], [3, 0], [3, 4]])).tolist() == [0, 3, 7]


def test_distance_to_polyline_pins() -> None:
    line = np.array([[0.0, 0.0], [0.0, 10.0], [-10.0, 10.0]])
    points = np.array([[0.3, 5.0], [-5.0, 10.5], [1.0, -1.0]])
    # beside the first leg, beside the second leg, beyond the first vertex (corner distance)
    assert distance_to_polyline_m(points, line) == pytest.approx([0.3, 0.5, math.sqrt(2)])


def test_polyline_needs_two_points() -> None:
    with pytest.raises(InputError, match="K >= 2"):
        distance_to_polyline_m(np.zeros((3, 2)), np.zeros((1, 2)))


def test_mode_fractions_sum_to_one() -> None:
    got = mode_fractions(["corridor"] * 3 + ["turn_left"])
    assert got == {"corridor": 0.75, "turn_left": 0.25}


def _metrics(**kw):
    n = 101
    y = np.linspace(0.0, 10.0, n)
    # 0.2 m off the centreline for the first 3 m, then 0.1 m: RMS after 3 m is 0.1 exactly
    x = np.where(y < 3.0, 0.2, 0.1)
    base = dict(
        world="corridor", seed=0, xy_m=np.c_[x, y], t_s=np.linspace(0, 20, n),
        clearance_m=np.full(n, 0.5), modes=["corridor"] * n,
        centreline_m=np.array([[0.0, -1.0], [0.0, 12.0]]), collided=False, goal_reached=True,
        truncated=False, frames=n, wall_time_s=1.0, goal_xy_m=(0.0, 9.0),
    )  # fmt: skip
    base.update(kw)
    return EpisodeMetrics.from_trajectory(**base)


def test_centreline_rms_skips_the_first_3_m() -> None:
    m = _metrics()
    assert m.centreline_rms_m == pytest.approx(0.1)
    assert m.centreline_rms_all_m > 0.1
    assert m.success
    assert m.time_s == pytest.approx(20.0)


def test_success_needs_goal_without_collision() -> None:
    assert not _metrics(collided=True).success
    assert not _metrics(goal_reached=False).success
    assert not _metrics(truncated=True).success


def test_json_has_contract_keys_and_no_nonfinite() -> None:
    data = _metrics(centreline_m=None, clearance_m=np.full(101, np.inf)).to_json()
    for key in (
        "world",
        "seed",
        "success",
        "collided",
        "goal_reached",
        "time_s",
        "path_length_m",
        "min_clearance_m",
        "centreline_rms_m",
        "mode_fractions",
    ):
        assert key in data
    assert data["centreline_rms_m"] is None
    assert data["min_clearance_m"] is None


def test_summary_table() -> None:
    runs = [_metrics(seed=s, collided=s == 1).to_json() for s in range(4)]
    (summary,) = summarise(runs)
    spl_mean = pytest.approx(0.75 * 9.0 / _PATH_M)  # three successes of SPL 9/P, one 0
    assert summary == WorldSummary(
        "corridor", 4, 0.75, 1, 0, 0, spl_mean, 0.5, pytest.approx(0.1), 20.0
    )
    table = format_table([summary])
    assert "75%" in table
    assert "SPL" in table.splitlines()[0]
    assert table.splitlines()[0].startswith("world")


# The _metrics path: 0.2 m off the line up to y = 3 (exclusive), then 0.1 m: 10 m of travel
# along y plus the 0.1 m side step between the samples at y = 2.9 and y = 3.0.
_PATH_M = 10.0 + (math.hypot(0.1, 0.1) - 0.1)


def test_arc_position_pins() -> None:
    line = np.array([[0.0, 0.0], [0.0, 10.0], [-10.0, 10.0]])
    points = np.array([[0.3, 5.0], [-4.0, 10.5], [1.0, -1.0], [0.5, 12.0]])
    # beside the first leg at y = 5; beside the second leg 4 m past the corner (10 + 4);
    # before the first vertex (clamped to 0); beyond the corner, nearest to it (10)
    assert arc_position_m(points, line) == pytest.approx([5.0, 14.0, 0.0, 10.0])


def test_spl_pins() -> None:
    # The start (0.2, 0) projects to 1 m along the centreline from (0, -1); the goal (0, 9)
    # to 10 m: L = 9 m. The path travelled is _PATH_M > L, so SPL = 9 / _PATH_M.
    m = _metrics()
    assert m.spl == pytest.approx(9.0 / _PATH_M)
    assert _metrics(collided=True).spl == 0.0
    assert _metrics(goal_xy_m=None).spl is None
    assert _metrics(centreline_m=None).spl is None
    # a path shorter than the centreline is capped at 1
    assert _metrics(goal_xy_m=(0.0, 50.0)).spl == 1.0
    # the shortest successful path ends on the goal disc's edge: L = 9 - 1 = 8 m, still
    # shorter than the path travelled, so SPL = 8 / _PATH_M
    assert _metrics(goal_radius_m=1.0).spl == pytest.approx(8.0 / _PATH_M)


def test_outcomes() -> None:
    assert _metrics().outcome == "goal"
    assert _metrics(collided=True).outcome == "collision"
    moving = _metrics(goal_reached=False, truncated=True)
    assert (moving.outcome, moving.blocked) == ("timeout", False)
    # standing still at y = 10 for the last BLOCKED_WINDOW_S of a 40 s episode
    t = np.linspace(0.0, 40.0, 401)
    y = np.minimum(t, 10.0)
    xy = np.c_[np.zeros_like(t), y]
    assert episode_outcome(xy_m=xy, t_s=t, collided=False, goal_reached=False) is Outcome.BLOCKED
    stopped = _metrics(
        xy_m=xy, t_s=t, clearance_m=np.full(401, 0.5), modes=["obstacle"] * 401,
        goal_reached=False, truncated=True, frames=401,
    )  # fmt: skip
    assert (stopped.outcome, stopped.blocked) == ("blocked", True)
    # still for less than the window (stopped at t = 10 s, ended at t = 19 s): a timeout
    short = t <= 10.0 + BLOCKED_WINDOW_S - 1.0
    assert (
        episode_outcome(xy_m=xy[short], t_s=t[short], collided=False, goal_reached=False)
        is Outcome.TIMEOUT
    )
    creeping = np.c_[np.zeros_like(t), t * 0.25]
    assert episode_outcome(xy_m=creeping, t_s=t, collided=False, goal_reached=False) is (
        Outcome.TIMEOUT
    )
    # the controller's own verdict wins over a timeout
    assert (
        episode_outcome(xy_m=creeping, t_s=t, collided=False, goal_reached=False, blocked=True)
        is Outcome.BLOCKED
    )
