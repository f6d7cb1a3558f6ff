"""Generated world families: geometry pins and validation."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from taunav.errors import WorldError
from taunav.experiments.families import (
    BACK_M,
    TAIL_M,
    BendFamily,
    CorridorFamily,
    WorldFamily,
    family_parameters,
    family_world,
)
from taunav.sim.world import World, world_clearance_m


def test_straight_corridor_geometry() -> None:
    world = CorridorFamily(width_m=3.0, length_m=10.0, p=0.02).world()
    left, right = world.walls
    # Walls 1.5 m either side of x = 0, from BACK_M behind the start to TAIL_M past the goal.
    assert left.points == ((-1.5, -BACK_M), (-1.5, 10.0 + TAIL_M))
    assert right.points == ((1.5, -BACK_M), (1.5, 10.0 + TAIL_M))
    assert (world.goal.x_m, world.goal.y_m) == (0.0, 10.0)
    assert world.centreline == ((0.0, 0.0), (0.0, 10.0))
    assert {w.texture.p for w in world.walls} == {0.02}
    assert [w.texture.seed for w in world.walls] == [1, 2]
    assert world.start.theta_rad == pytest.approx(math.pi / 2)
    assert world.time_limit_s == 80.0  # 8 s per metre of centreline
    assert float(world_clearance_m(world, (0.0, 0.0))) == pytest.approx(1.5)


def test_l_bend_matches_the_l_turn_layout() -> None:
    # 90 deg: the mitre points are the corners of the two walls, h = w/2 from the corner on
    # both axes; the goal is exit_m along -x from the corner.
    world = BendFamily(width_m=2.7, leg_m=14.2, exit_m=13.8, bend_deg=90).world()
    inner, outer = world.walls
    assert inner.points[1] == pytest.approx((-1.35, 14.2 - 1.35))
    assert outer.points[1] == pytest.approx((1.35, 14.2 + 1.35))
    assert (world.goal.x_m, world.goal.y_m) == pytest.approx((-13.8, 14.2))
    assert world.centreline[-1] == pytest.approx((-13.8, 14.2))


@settings(max_examples=30, deadline=None)
@given(
    width=st.floats(1.0, 4.0), bend=st.floats(0.0, 120.0), leg=st.floats(8.0, 20.0),
    exit_=st.floats(8.0, 20.0),
)  # fmt: skip
def test_bend_walls_stay_half_a_width_from_the_centreline(width, bend, leg, exit_) -> None:
    world = BendFamily(width_m=width, leg_m=leg, exit_m=exit_, bend_deg=bend).world()
    assert_walls_half_a_width_away(world, width)


def assert_walls_half_a_width_away(world: World, width: float) -> None:
    line = np.asarray(world.centreline)
    # sample the centreline away from its ends (the walls are open there)
    samples = [a + t * (b - a) for a, b in itertools.pairwise(line)
               for t in np.linspace(0.05, 0.95, 9)]  # fmt: skip
    # Both walls are offset curves of the centreline: every wall point is at least w/2 from it,
    # and along each leg one wall runs at exactly w/2 (the inner one stops at its mitre point,
    # (w/2) / cos(bend/2) from the corner, but the outer one carries on).
    clearance = world_clearance_m(world, np.asarray(samples))
    assert clearance == pytest.approx(np.full(len(samples), width / 2), abs=1e-6)


def test_bend_zero_is_straight_and_bad_values_are_named() -> None:
    straight = BendFamily(bend_deg=0).world()
    assert len(straight.walls[0].points) == 2
    with pytest.raises(WorldError, match=r"family bend\.bend_deg: expected a number in \[0, 150\]"):
        BendFamily(bend_deg=-5)
    with pytest.raises(WorldError, match=r"needs legs longer than"):
        BendFamily(width_m=4.0, bend_deg=150, leg_m=5.0)
    with pytest.raises(WorldError, match=r"family corridor\.p: expected a number in \[0, 1\]"):
        CorridorFamily(p=1.5)
    with pytest.raises(WorldError, match=r"unknown parameter 'angle'; expected some of"):
        family_world(WorldFamily.BEND, {"angle": 30})
    assert "bend_deg" in family_parameters(WorldFamily.BEND)
    assert "bend_deg" not in family_parameters(WorldFamily.CORRIDOR)


def test_u_turn_runs_back_beside_the_first_leg() -> None:
    # Two 90 deg left corners 3.2 m apart: corner 1 at (0, 10), corner 2 at (-3.2, 10), the
    # goal 8 m down -y from corner 2. The inner (left) wall's mitre points are w/2 = 1.1 m
    # inside both corners: (-1.1, 8.9) and (-3.2 + 1.1, 8.9), so the divider between the legs
    # is 3.2 - 2.2 = 1.0 m thick.
    world = BendFamily(width_m=2.2, leg_m=10.0, exit_m=8.0, bend_deg=90, then_deg=90).world()
    inner, outer = world.walls
    assert inner.points[1] == pytest.approx((-1.1, 8.9))
    assert inner.points[2] == pytest.approx((-2.1, 8.9))
    assert outer.points[1] == pytest.approx((1.1, 11.1))
    assert outer.points[2] == pytest.approx((-4.3, 11.1))
    assert np.asarray(world.centreline) == pytest.approx(
        np.array([(0.0, 0.0), (0.0, 10.0), (-3.2, 10.0), (-3.2, 2.0)])
    )
    assert (world.goal.x_m, world.goal.y_m) == pytest.approx((-3.2, 2.0))
    assert world.time_limit_s == pytest.approx(8.0 * 21.2)


def test_z_turn_goes_left_then_right() -> None:
    # Left at (0, 10), right 3 m on at (-3, 10): the exit runs along +y again.
    world = BendFamily(width_m=2.2, leg_m=10.0, exit_m=8.0, bend_deg=90, then_deg=-90,
                       gap_m=3.0).world()  # fmt: skip
    assert world.centreline[-1] == pytest.approx((-3.0, 18.0))
    left, right = world.walls
    # Left wall: inner at corner 1, outer at corner 2; right wall the other way round.
    assert np.asarray(left.points[1:3]) == pytest.approx(np.array([(-1.1, 8.9), (-4.1, 8.9)]))
    assert np.asarray(right.points[1:3]) == pytest.approx(np.array([(1.1, 11.1), (-1.9, 11.1)]))


@settings(max_examples=30, deadline=None)
@given(
    width=st.floats(1.0, 3.0), bend=st.floats(10.0, 120.0), then=st.floats(-120.0, 60.0),
    extra=st.floats(0.3, 4.0),
)  # fmt: skip
def test_two_bend_walls_stay_half_a_width_from_the_centreline(width, bend, then, extra) -> None:
    assume(abs(then) >= 1.0)
    reach = width / 2 * (math.tan(math.radians(bend) / 2) + math.tan(math.radians(abs(then)) / 2))
    world = BendFamily(width_m=width, leg_m=10.0, exit_m=10.0, bend_deg=bend, then_deg=then,
                       gap_m=reach + extra).world()  # fmt: skip
    assert_walls_half_a_width_away(world, width)


def test_two_bend_values_are_named() -> None:
    with pytest.raises(
        WorldError, match=r"family bend\.then_deg: expected a number in \[-150, 150\]"
    ):
        BendFamily(then_deg=-170)
    with pytest.raises(WorldError, match=r"bend_deg \+ then_deg = 210 turns the exit back"):
        BendFamily(bend_deg=120, then_deg=90)
    with pytest.raises(WorldError, match=r"need gap_m >= 2\.40, got 2"):
        BendFamily(width_m=2.2, bend_deg=90, then_deg=-90, gap_m=2.0)
    # then_deg = 0 leaves gap_m unused: the one-bend world, whatever gap_m says.
    assert BendFamily(gap_m=0.1).world() == BendFamily().world()
    assert "then_deg" in family_parameters(WorldFamily.BEND)
