"""Rest points, linearisations, eigenvalues and gain conditions of the subsystems (ch. 6.1, 7.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from taunav.theory import (
    SingleWall,
    TauBalancing,
    TheoryDomainError,
    TwoPairTauBalancing,
    WallSide,
    eigenvalues_of,
    find_rest_points,
    jacobian_numeric,
    subsystem_field,
)
from taunav.theory.checks import (
    Subsystem,
    eigenvalue_distance,
    linearisation_errors,
    printed_condition_gap,
    random_law,
)


def _numeric_eigenvalues(law: TauBalancing | TwoPairTauBalancing | SingleWall) -> np.ndarray:
    return np.asarray(eigenvalues_of(jacobian_numeric(subsystem_field(law), law.rest_point())))


def test_double_root_pin() -> None:
    # f = 1, R = 1, k = 0.5: T = -2 f^2 k (1+R) = -2, D = 2 f k = 1, so lambda^2 + 2 lambda + 1 = 0
    # and lambda = -1 twice; k* = 2 / (f^3 (1+R)^2) = 0.5 exactly.
    law = TauBalancing(gain=0.5, focal=1.0, half_width_m=1.0)
    assert law.critical_gain() == pytest.approx(0.5)
    assert law.eigenvalues() == (pytest.approx(-1.0), pytest.approx(-1.0))
    assert law.eigenvalues_printed() == (pytest.approx(-1.0), pytest.approx(-1.0))


def test_single_wall_rest_point_pin() -> None:
    # f = 1, R = 2, c = 1.8: tau_r = f (R - x + 1) = c at x = 3 - 1.8 = 1.2
    law = SingleWall(gain=1.0, setpoint_s=1.8, focal=1.0, wall_distance_m=2.0)
    assert law.rest_point() == (pytest.approx(1.2), pytest.approx(math.pi / 2))
    assert law.rest_point_printed() == (pytest.approx(1.2), pytest.approx(math.pi / 2))
    left = SingleWall(gain=1.0, setpoint_s=1.8, focal=1.0, wall_distance_m=2.0, side=WallSide.LEFT)
    assert left.rest_point() == (pytest.approx(-1.2), pytest.approx(math.pi / 2))
    x, theta = law.rest_point()
    assert law.turn_rate_radps(x, theta) == pytest.approx(0.0, abs=1e-12)
    # k* = 4 / (f c^2) = 4 / 3.24
    assert law.critical_gain() == pytest.approx(4.0 / 3.24)


def test_rest_points_are_unique() -> None:
    tb = TauBalancing(gain=0.7, focal=0.74, half_width_m=1.0)
    found = find_rest_points(tb, x_range_m=(-1.0, 1.0), n_seeds=6)
    assert len(found) == 1
    assert found[0] == (pytest.approx(0.0, abs=1e-9), pytest.approx(math.pi / 2))
    sw = SingleWall(gain=1.0, setpoint_s=1.8, focal=1.0, wall_distance_m=2.0)
    found = find_rest_points(sw, x_range_m=(-8.0, 2.0), n_seeds=6)
    assert [p[0] for p in found] == [pytest.approx(1.2)]


@st.composite
def laws(draw: st.DrawFn) -> TauBalancing | TwoPairTauBalancing | SingleWall:
    kind = draw(st.sampled_from(list(Subsystem)))
    seed = draw(st.integers(0, 2**32 - 1))
    return random_law(np.random.default_rng(seed), kind)


@settings(max_examples=120, deadline=None)
@given(laws())
def test_derived_eigenvalues_match_the_numerical_jacobian(
    law: TauBalancing | TwoPairTauBalancing | SingleWall,
) -> None:
    jac = jacobian_numeric(subsystem_field(law), law.rest_point())
    trace, det = float(np.trace(jac)), float(np.linalg.det(jac))
    # near a double root eigenvalues are square-root sensitive to rounding; skip that sliver
    assume(abs(trace * trace / 4.0 - det) > 1e-6 * max(1.0, trace * trace))
    assert np.max(np.abs(law.jacobian() - jac)) < 1e-6
    assert eigenvalue_distance(law.eigenvalues(), eigenvalues_of(jac)) < 1e-6
    assert all(lam.real < 0 for lam in law.eigenvalues())
    assert law.no_oscillation() == all(lam.imag == 0 for lam in eigenvalues_of(jac))


@pytest.mark.parametrize(
    "subsystem", [Subsystem.TAU_BALANCING, Subsystem.SINGLE_WALL_RIGHT, Subsystem.SINGLE_WALL_LEFT]
)
def test_printed_forms_hold_where_the_thesis_is_right(subsystem: Subsystem) -> None:
    errors = linearisation_errors(np.random.default_rng(3), subsystem, samples=40)
    assert errors.matrix_printed < 1e-6
    assert errors.eigen_printed < 1e-6
    assert errors.condition_mismatches_printed == 0
    assert errors.condition_mismatches_derived == 0


def test_printed_eigenvalues_of_6_5_do_not_follow_from_its_matrix() -> None:
    # Erratum E2: default-camera focal lengths, R = 1, k_f = 0.3, k_m = 0.05.
    law = TwoPairTauBalancing(
        gain_far=0.3, gain_mid=0.05, focal_far=0.739, focal_mid=1.663, half_width_m=1.0
    )
    jac = jacobian_numeric(subsystem_field(law), law.rest_point())
    assert np.max(np.abs(law.jacobian_printed() - jac)) < 1e-8  # the matrix is right
    numeric = eigenvalues_of(jac)
    assert eigenvalue_distance(law.eigenvalues(), numeric) < 1e-8
    assert eigenvalue_distance(law.eigenvalues_printed(), numeric) > 1.0  # the formula is not


def test_printed_condition_of_6_4_is_not_sufficient() -> None:
    # Erratum E3: f_f^3 k_f + f_m^3 k_m = 0.04 + 0.46875 = 0.50875 > 2/(1+R)^2 = 0.5, but
    # (1+R)^2 S2^2 = 4 * 0.3875^2 = 0.60 < 2 S1 = 2.15: complex eigenvalues -0.775 +- 1.245j.
    law = TwoPairTauBalancing(
        gain_far=5.0, gain_mid=0.03, focal_far=0.2, focal_mid=2.5, half_width_m=1.0
    )
    assert law.no_oscillation_printed()
    assert not law.no_oscillation()
    assert law.discriminant() == pytest.approx(4 * 0.3875**2 - 2.15)
    low, high = law.eigenvalues()
    assert low.real == pytest.approx(-0.775)
    assert abs(low.imag) == pytest.approx(math.sqrt(2.15 - 4 * 0.3875**2))
    assert high == low.conjugate()
    gap = printed_condition_gap(np.random.default_rng(1), samples=30)
    assert gap.counterexamples == 30
    assert gap.max_threshold_ratio > 1.0


def test_equal_focals_make_the_printed_condition_exact() -> None:
    # f_f = f_m: (sum k f^2)^2 = (sum k f)(sum k f^3), so both conditions coincide
    for k in np.linspace(0.05, 2.0, 40):
        law = TwoPairTauBalancing(
            gain_far=float(k), gain_mid=0.5 * float(k), focal_far=0.8, focal_mid=0.8,
            half_width_m=1.0,
        )  # fmt: skip
        assert law.no_oscillation() == law.no_oscillation_printed()


def test_speed_enters_the_corridor_bound_but_not_the_single_wall_bound() -> None:
    slow = TauBalancing(gain=1.0, focal=0.7, half_width_m=1.0)
    fast = TauBalancing(gain=1.0, focal=0.7, half_width_m=1.0, speed_mps=2.0)
    assert fast.critical_gain() == pytest.approx(4.0 * slow.critical_gain())
    wall = SingleWall(gain=1.0, setpoint_s=2.0, focal=0.7, wall_distance_m=1.0)
    wall_fast = SingleWall(gain=1.0, setpoint_s=2.0, focal=0.7, wall_distance_m=1.0, speed_mps=2.0)
    assert wall.eigenvalues() == pytest.approx(wall_fast.eigenvalues())
    assert np.allclose(
        np.asarray(_numeric_eigenvalues(wall_fast)), np.asarray(wall.eigenvalues()), atol=1e-8
    )


@pytest.mark.parametrize(
    ("factory", "name"),
    [
        (lambda: TauBalancing(gain=0.0, focal=1.0, half_width_m=1.0), "gain"),
        (lambda: TauBalancing(gain=1.0, focal=-1.0, half_width_m=1.0), "focal"),
        (lambda: TauBalancing(gain=1.0, focal=1.0, half_width_m=0.0), "half_width_m"),
        (
            lambda: TwoPairTauBalancing(
                gain_far=1.0, gain_mid=-0.1, focal_far=0.5, focal_mid=1.0, half_width_m=1.0
            ),
            "gain_mid",
        ),
        (lambda: SingleWall(gain=1.0, setpoint_s=-1.0, focal=1.0, wall_distance_m=1.0), "setpoint"),
        # c <= f / v puts the rest point beyond the wall (erratum E8)
        (lambda: SingleWall(gain=1.0, setpoint_s=0.9, focal=1.0, wall_distance_m=1.0), "setpoint"),
        (lambda: SingleWall(gain=1.0, setpoint_s=2.0, focal=1.0, wall_distance_m=-2.0), "wall"),
        (
            lambda: SingleWall(
                gain=1.0, setpoint_s=2.0, focal=1.0, wall_distance_m=1.0, side="right"
            ),
            "side",
        ),
    ],
)
def test_domain_errors(factory: object, name: str) -> None:
    with pytest.raises(TheoryDomainError, match=name):
        factory()  # type: ignore[operator]
