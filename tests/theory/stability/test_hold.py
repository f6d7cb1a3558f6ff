"""The sample-and-hold map g of ch. 7.4: its derivative and the contraction gain range."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.theory import (
    TheoryDomainError,
    WallSide,
    contraction_gain_limit,
    hold_map,
    hold_map_derivative,
    hold_map_derivative_printed,
    hold_map_lipschitz,
)


def test_hold_map_fixed_point_pin() -> None:
    # f = 1, x = x* = R + 1 - c = 1.2, phi = 0: tau_r = (R - x + 1) / 1 = 1.8 = c, so g(0) = 0
    assert hold_map(
        0.0, x_m=1.2, gain=2.0, period_s=0.1, setpoint_s=1.8, wall_distance_m=2.0
    ) == pytest.approx(0.0, abs=1e-12)
    # there q = 1 + (R - x) = 1.8, so g'(0) = 1 - h k q = 1 - 0.1 * 2 * 1.8 = 0.64
    assert hold_map_derivative(
        0.0, x_m=1.2, gain=2.0, period_s=0.1, wall_distance_m=2.0
    ) == pytest.approx(0.64)


@settings(max_examples=80, deadline=None)
@given(
    st.floats(-1.5, 1.5),
    st.floats(-0.7, 0.7),
    st.floats(0.1, 3.0),
    st.sampled_from(list(WallSide)),
)
def test_hold_map_derivative_matches_central_differences(
    x: float, phi: float, gain: float, side: WallSide
) -> None:
    def g(p: float) -> float:
        return hold_map(
            p, x_m=x, gain=gain, period_s=0.1, setpoint_s=1.8, wall_distance_m=2.0, side=side
        )

    h = 1e-6
    numeric = (g(phi + h) - g(phi - h)) / (2 * h)
    kwargs = {"x_m": x, "gain": gain, "period_s": 0.1, "wall_distance_m": 2.0, "side": side}
    assert hold_map_derivative(phi, **kwargs) == pytest.approx(numeric, abs=1e-6)  # type: ignore[arg-type]
    assert hold_map_derivative_printed(phi, **kwargs) == pytest.approx(numeric, abs=1e-6)  # type: ignore[arg-type]


@settings(max_examples=40, deadline=None)
@given(
    st.floats(-1.0, 1.5),
    st.floats(0.05, 0.7),
    st.floats(0.02, 0.5),
    st.sampled_from(list(WallSide)),
)
def test_contraction_exactly_below_the_gain_limit(
    x: float, half_width_rad: float, period: float, side: WallSide
) -> None:
    interval = (-half_width_rad, half_width_rad)
    x_side = x if side is WallSide.RIGHT else -x
    limit = contraction_gain_limit(
        x_m=x_side, period_s=period, wall_distance_m=2.0, phi_interval_rad=interval, side=side
    )

    def lipschitz(k: float) -> float:
        return hold_map_lipschitz(
            x_m=x_side, gain=k, period_s=period, wall_distance_m=2.0,
            phi_interval_rad=interval, side=side,
        )  # fmt: skip

    assert lipschitz(0.99 * limit) < 1.0
    assert lipschitz(0.2 * limit) < 1.0
    assert lipschitz(1.01 * limit) > 1.0


def test_iterating_g_inside_the_limit_converges() -> None:
    interval = (-0.4, 0.4)
    limit = contraction_gain_limit(
        x_m=1.2, period_s=0.1, wall_distance_m=2.0, phi_interval_rad=interval
    )
    phi = 0.35
    for _ in range(200):
        phi = hold_map(
            phi, x_m=1.2, gain=0.9 * limit, period_s=0.1, setpoint_s=1.8, wall_distance_m=2.0
        )
    assert phi == pytest.approx(0.0, abs=1e-9)


def test_printed_interval_is_not_a_contraction_domain() -> None:
    # Erratum E7: (-pi/4, 3pi/4) contains pi/4, where the feature leaves view (f = 1)
    with pytest.raises(TheoryDomainError, match="phi_interval_rad"):
        contraction_gain_limit(
            x_m=1.2, period_s=0.1, wall_distance_m=2.0,
            phi_interval_rad=(-math.pi / 4 + 0.01, 3 * math.pi / 4 - 0.01),
        )  # fmt: skip
    # however small h k, |g'| exceeds 1 close enough to pi/4
    assert (
        abs(
            hold_map_derivative_printed(
                math.pi / 4 - 1e-4, x_m=1.2, gain=1e-3, period_s=0.1, wall_distance_m=2.0
            )
        )
        > 1.0
    )
    with pytest.raises(TheoryDomainError, match="singular"):
        hold_map_derivative_printed(
            math.pi / 4, x_m=1.2, gain=1.0, period_s=0.1, wall_distance_m=2.0
        )
