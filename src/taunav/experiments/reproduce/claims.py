"""The claims of ch. 6-8 that have no figure: the ``claims`` study.

Closed-form taus against a direct construction, rest points, the printed linearisations,
eigenvalues and no-oscillation conditions of (6.3), (6.5), (7.4) and the left-wall subsystem
(with simulations), Hurwitz stability, the left-wall subsystem as printed (erratum E6), the
sample-and-hold map of ch. 7.4 (erratum E7) and the turn-rate bound (8.2), from
:mod:`taunav.theory`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from taunav.experiments.reproduce.params import F_FAR, R_CORRIDOR_M, R_WALL_M, TURN
from taunav.experiments.reproduce.registry import Claim, Study, Verdict, verdict
from taunav.theory import checks
from taunav.theory.corridor import WallSide
from taunav.theory.eulerian import ExitReason, simulate_sample_and_hold
from taunav.theory.stability import (
    SingleWall,
    TauBalancing,
    contraction_gain_limit,
    find_rest_points,
    hold_map,
    hold_map_derivative,
    hold_map_derivative_printed,
    hold_map_lipschitz,
    jacobian_numeric,
)
from taunav.theory.turns import max_turn_radius_m, min_turn_rate_by_simulation, min_turn_rate_radps

if TYPE_CHECKING:
    from pathlib import Path

__all__ = ["studies"]


@dataclass(frozen=True)
class _LeftWallAsPrinted:
    """The left-wall subsystem exactly as printed after (7.6): theta' = k (tau_r - c) (typo)."""

    gain: float
    setpoint_s: float
    focal: float
    wall_distance_m: float
    speed_mps: float = 1.0

    def turn_rate_radps(self, x_m: float, theta_rad: float) -> float:
        s, c = math.sin(theta_rad), math.cos(theta_rad)
        tau_r = self.focal * (self.wall_distance_m - x_m + s) / (s + self.focal * c)
        return self.gain * (tau_r - self.setpoint_s)

    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        phi = math.atan(self.focal)
        return ((-math.inf, self.wall_distance_m), (-phi, math.pi - phi))

    def rest_point(self) -> tuple[float, float]:
        return (
            (self.focal * (1.0 + self.wall_distance_m) - self.setpoint_s) / self.focal,
            math.pi / 2,
        )


def _claims(out_dir: Path, *, fast: bool) -> list[Claim]:  # noqa: ARG001  (writes no figure)
    rng = np.random.default_rng(2024)
    n_lin = 60 if fast else 400
    n_osc = 3 if fast else 10
    claims: list[Claim] = []

    cf = checks.closed_form_errors(rng, samples=150 if fast else 2000)
    claims.append(
        Claim(
            "closed-forms",
            "ch. 6.1 (O_l, O_r, tau_l, tau_r, eq. 6.2), ch. 7.2 (tau_r simplified)",
            "feature positions and taus in closed form for a pinhole of focal f = tan(phi) in a "
            "corridor of half-width R",
            f"{cf.samples} random states (f, R, v, x, theta): max |difference| vs a direct "
            f"ray-wall construction and eq. (3.2): O_l {cf.feature_left_m:.1e} m, O_r "
            f"{cf.feature_right_m:.1e} m, tau_l {cf.tau_left_s:.1e} s, tau_r {cf.tau_right_s:.1e}"
            f" s, long vs simplified {cf.tau_printed_s:.1e} s, (6.2) {cf.difference_s:.1e} s, "
            f"single wall {cf.single_wall_s:.1e} s",
            verdict(cf.worst() < 1e-9),
        )
    )

    tb = TauBalancing(gain=0.5, focal=F_FAR, half_width_m=R_CORRIDOR_M)
    sw = SingleWall(gain=1.0, setpoint_s=1.8, focal=F_FAR, wall_distance_m=R_WALL_M)
    rest_tb = find_rest_points(tb, x_range_m=(-R_CORRIDOR_M, R_CORRIDOR_M), n_seeds=8)
    rest_sw = find_rest_points(sw, x_range_m=(-10.0, R_WALL_M), n_seeds=8)
    printed_sw = sw.rest_point_printed()
    ok_rest = (
        len(rest_tb) == 1 and math.dist(rest_tb[0], (0.0, math.pi / 2)) < 1e-8
        and len(rest_sw) == 1 and math.dist(rest_sw[0], printed_sw) < 1e-8
    )  # fmt: skip
    claims.append(
        Claim(
            "rest-points",
            "ch. 6.1 (6.3), ch. 7.2 (7.4)",
            "(0, pi/2) is the only rest point of (6.3) in -R < x < R, phi < theta < pi - phi; "
            "((f + fR - c)/f, pi/2) the only one of (7.4)",
            f"root finding from a grid of seeds (f = {F_FAR:.3f}): (6.3) {len(rest_tb)} rest "
            f"point(s) {[(round(a, 9), round(b, 9)) for a, b in rest_tb]}; (7.4) with R = 2, "
            f"c = 1.8: {len(rest_sw)} at {[(round(a, 9), round(b, 9)) for a, b in rest_sw]}, "
            f"printed x = {printed_sw[0]:.9f}",
            verdict(ok_rest),
        )
    )

    names = {
        checks.Subsystem.TAU_BALANCING: ("(6.3)", "ch. 6.1"),
        checks.Subsystem.TWO_PAIR: ("(6.5)", "ch. 6.1"),
        checks.Subsystem.SINGLE_WALL_RIGHT: ("(7.4)", "ch. 7.2, eq. (7.5)"),
        checks.Subsystem.SINGLE_WALL_LEFT: ("left-wall subsystem", "ch. 7.2, after (7.6)"),
    }
    for subsystem, (name, source) in names.items():
        lin = checks.linearisation_errors(rng, subsystem, samples=n_lin)
        claims.append(
            Claim(
                f"matrix-{subsystem.value}",
                source,
                f"linearisation of {name} about its rest point as printed",
                f"{lin.samples} random parameter sets (v = 1): max |J_printed - J_numeric| = "
                f"{lin.matrix_printed:.1e} (central differences + Richardson); derived matrix "
                f"for random v: {lin.matrix_derived:.1e}",
                verdict(lin.matrix_printed < 1e-6 and lin.matrix_derived < 1e-6),
            )
        )
        printed_ok = lin.eigen_printed < 1e-6
        eig_claim = Claim(
            f"eig-{subsystem.value}",
            source,
            f"eigenvalues of the linearised {name} as printed",
            f"printed formula vs eigenvalues of the numerical Jacobian, {lin.samples} random "
            f"sets: max abs diff {lin.eigen_printed:.1e}"
            + ("" if printed_ok else f" (worst at {lin.example})"),
            verdict(printed_ok),
            corrected=""
            if printed_ok
            else f"derived eigenvalues (trace/determinant of the printed matrix): max abs diff "
            f"{lin.eigen_derived:.1e}",
            corrected_verdict=None if printed_ok else verdict(lin.eigen_derived < 1e-6),
            erratum="" if printed_ok else "E2",
        )
        claims.append(eig_claim)
        condition = {
            checks.Subsystem.TAU_BALANCING: "k > 2/(f^3 (1+B)^2), B read as R",
            checks.Subsystem.TWO_PAIR: "(f_f^3 k_f + f_m^3 k_m) > 2/(1+R)^2",
            checks.Subsystem.SINGLE_WALL_RIGHT: "k > 4/(f c^2)",
            checks.Subsystem.SINGLE_WALL_LEFT: "k > 4/(f c^2)",
        }[subsystem]
        extra = ""
        gap_ok = True
        if subsystem is checks.Subsystem.TWO_PAIR:
            gap = checks.printed_condition_gap(rng, samples=n_lin)
            gap_ok = gap.counterexamples == 0
            extra = (
                f"; with gains scaled between the printed and the derived threshold, "
                f"{gap.counterexamples}/{gap.samples} random laws meet the printed condition "
                f"yet have complex eigenvalues (thresholds differ by up to "
                f"x{gap.max_threshold_ratio:.2f})"
            )
        osc = checks.oscillation_check(rng, subsystem, samples=n_osc)
        printed_ok = lin.condition_mismatches_printed == 0 and gap_ok
        derived_ok = lin.condition_mismatches_derived == 0 and osc.agree == osc.runs
        sim_text = (
            f"simulated from near the rest point at 0.3x and 3x the critical gain ({osc.runs} "
            f"runs): oscillates (>= 2 crossings) exactly when the derived condition fails in "
            f"{osc.agree}/{osc.runs}; crossings below {list(osc.crossings_below)}, above "
            f"{list(osc.crossings_above)}"
        )
        if subsystem is checks.Subsystem.TWO_PAIR:
            claims.append(
                Claim(
                    f"condition-{subsystem.value}",
                    source,
                    f"no oscillation iff {condition}",
                    f"printed condition vs real eigenvalues on {lin.samples} random sets: "
                    f"{lin.condition_mismatches_printed} mismatches{extra}",
                    verdict(printed_ok),
                    corrected=(
                        "derived (1+R)^2 (k_f f_f^2 + k_m f_m^2)^2 > 2 v^2 (k_f f_f + k_m f_m): "
                        f"{lin.condition_mismatches_derived} mismatches; {sim_text}"
                    ),
                    corrected_verdict=verdict(derived_ok),
                    erratum="E3",
                )
            )
        else:
            claims.append(
                Claim(
                    f"condition-{subsystem.value}",
                    source,
                    f"no oscillation (real eigenvalues) iff {condition}",
                    f"condition vs real eigenvalues on {lin.samples} random sets: "
                    f"{lin.condition_mismatches_printed} mismatches; {sim_text}",
                    verdict(printed_ok and derived_ok),
                    erratum="E1" if subsystem is checks.Subsystem.TAU_BALANCING else "",
                )
            )

    stable = all(
        lam.real < 0.0
        for _ in range(50)
        for sub in checks.Subsystem
        for lam in checks.random_law(rng, sub).eigenvalues()
    )
    claims.append(
        Claim(
            "hurwitz",
            "ch. 6.1, 7.2",
            "the eigenvalues are always in the left half plane (asymptotic stability) for any "
            "positive gains",
            f"trace < 0 and determinant > 0 for 200 random laws of the four subsystems: {stable}",
            verdict(stable),
        )
    )

    typo = _LeftWallAsPrinted(gain=1.0, setpoint_s=1.8, focal=F_FAR, wall_distance_m=R_WALL_M)
    typo_j = jacobian_numeric(
        lambda x, t: (math.cos(t), typo.turn_rate_radps(x, t)), typo.rest_point()
    )
    typo_eigs = np.linalg.eigvals(typo_j)
    left = SingleWall(
        gain=1.0, setpoint_s=1.8, focal=F_FAR, wall_distance_m=R_WALL_M, side=WallSide.LEFT
    )
    left_j = jacobian_numeric(
        lambda x, t: (math.cos(t), left.turn_rate_radps(x, t)), left.rest_point()
    )
    claims.append(
        Claim(
            "left-wall-subsystem",
            "ch. 7.2, subsystem after (7.6)",
            "x' = cos theta, theta' = k (tau_r - c), rest point ((c - fR - f)/f, pi/2), same "
            "matrix [[0, -1], [fk, -kfc]]",
            f"as printed (with tau_r) the rest point is ({typo.rest_point()[0]:.3f}, pi/2), not "
            f"(c - fR - f)/f = {left.rest_point_printed()[0]:.3f}, and its Jacobian "
            f"{np.round(typo_j, 4).tolist()} has eigenvalues {np.round(typo_eigs, 4).tolist()} "
            "(a saddle: unstable)",
            Verdict.DISAGREE,
            corrected=(
                f"with tau_l: rest point {left.rest_point()[0]:.3f} = printed, Jacobian "
                f"{np.round(left_j, 4).tolist()}"
                f" = printed {left.jacobian_printed().round(4).tolist()}"
            ),
            corrected_verdict=verdict(
                abs(left.rest_point()[0] - left.rest_point_printed()[0]) < 1e-12
            ),
            erratum="E6",
        )
    )
    claims.extend(_hold_claims(rng, fast=fast))
    claims.extend(_turn_bound_claims(fast=fast))
    return claims


def _hold_claims(rng: np.random.Generator, *, fast: bool) -> list[Claim]:
    radius, setpoint, period = 2.0, 1.8, 0.1
    x_rest = (1.0 + radius) - setpoint  # f = 1
    worst = 0.0
    for _ in range(50 if fast else 500):
        side = WallSide.RIGHT if rng.random() < 0.5 else WallSide.LEFT
        x = float(rng.uniform(-1.5, 1.5))
        phi = float(rng.uniform(-0.7, 0.7))
        k = float(rng.uniform(0.1, 3.0))
        h = 1e-6

        def g(p: float, x: float = x, k: float = k, side: WallSide = side) -> float:
            return hold_map(
                p, x_m=x, gain=k, period_s=period, setpoint_s=setpoint,
                wall_distance_m=radius, side=side,
            )  # fmt: skip

        numeric = (g(phi + h) - g(phi - h)) / (2.0 * h)
        printed = hold_map_derivative_printed(
            phi, x_m=x, gain=k, period_s=period, wall_distance_m=radius, side=side
        )
        derived = hold_map_derivative(
            phi, x_m=x, gain=k, period_s=period, wall_distance_m=radius, side=side
        )
        worst = max(worst, abs(printed - numeric), abs(derived - numeric))
    phis = np.linspace(-math.pi / 4 + 1e-6, 3 * math.pi / 4 - 1e-6, 2001)
    xs = np.linspace(-5.0, radius - 1e-6, 41)
    numerator_min = min(
        float(np.min(1.0 + (radius - x) * (np.cos(phis) + np.sin(phis)))) for x in xs
    )
    near = math.pi / 4 - 1e-3
    blow_up = abs(
        hold_map_derivative_printed(
            near, x_m=x_rest, gain=1e-3, period_s=period, wall_distance_m=radius
        )
    )
    interval = (-0.4, 0.4)
    limit = contraction_gain_limit(
        x_m=x_rest, period_s=period, wall_distance_m=radius, phi_interval_rad=interval
    )

    def lipschitz(k: float) -> float:
        return hold_map_lipschitz(
            x_m=x_rest, gain=k, period_s=period, wall_distance_m=radius, phi_interval_rad=interval
        )

    inside, outside = lipschitz(0.98 * limit), lipschitz(1.02 * limit)
    law = SingleWall(gain=0.5 * limit, setpoint_s=setpoint, focal=1.0, wall_distance_m=radius)
    traj = simulate_sample_and_hold(
        law, start=(x_rest - 0.5, 0.0, math.pi / 2 + 0.3), duration_s=30.0, period_s=period
    )
    final_x = abs(float(traj.x_m[-1]) - x_rest)
    final_t = abs(float(traj.theta_rad[-1]) - math.pi / 2)
    return [
        Claim(
            "hold-map-derivative",
            "ch. 7.4, g'(phi)",
            "g'(phi) = 1 - hk (1 + (R - x)(cos phi + sin phi)) / (cos phi - sin phi)^2 (right), "
            "1 - hk (1 + (R + x)(cos phi - sin phi)) / (cos phi + sin phi)^2 (left), f = v = 1",
            f"vs central differences of g on random (x, phi, k), both sides: max abs diff "
            f"{worst:.1e}",
            verdict(worst < 1e-6),
        ),
        Claim(
            "hold-map-numerator",
            "ch. 7.4",
            "the numerator of g' is positive for x < R and -pi/4 < phi < 3pi/4",
            f"minimum of 1 + (R - x)(cos phi + sin phi) on that set (R = 2, grid): "
            f"{numerator_min:.3g}",
            verdict(numerator_min > 0.0),
        ),
        Claim(
            "hold-map-contraction",
            "ch. 7.4",
            "a sufficiently small k makes g a contraction on x < R, -pi/4 < phi < 3pi/4",
            f"the interval contains phi = pi/4, where cos phi - sin phi = 0 (the feature leaves "
            f"view) and g' is unbounded: at phi = pi/4 - 1e-3 with hk = 1e-4, |g'| = "
            f"{blow_up:.3g} > 1, so no k > 0 works on it",
            Verdict.DISAGREE,
            corrected=(
                f"on the closed interval [{interval[0]:.3f}, {interval[1]:.3f}] (inside "
                f"-pi/4 < phi < pi/4) at x = x* = {x_rest:g}, h = {period} s: g is a contraction "
                f"iff 0 < k < 2/(h max q) = {limit:.4f}; max|g'| = {inside:.4f} at 0.98x, "
                f"{outside:.4f} at 1.02x"
            ),
            corrected_verdict=verdict(inside < 1.0 < outside),
            erratum="E7",
        ),
        Claim(
            "hold-convergence",
            "ch. 7.4, eq. (7.7)",
            "the sample-and-hold Single Wall law guides the vehicle onto x = (f + fR - c)/f for "
            "a range of k and small h",
            f"simulated (7.7), h = {period} s, k = {0.5 * limit:.3f} (half the contraction "
            f"limit), start ({x_rest - 0.5:g}, 0, pi/2 + 0.3): after 30 s |x - x*| = "
            f"{final_x:.1e} m, |theta - pi/2| = {final_t:.1e} rad ({traj.exit_reason.value})",
            verdict(traj.exit_reason is ExitReason.COMPLETED and final_x < 1e-3 and final_t < 1e-3),
        ),
    ]


def _turn_bound_claims(*, fast: bool) -> list[Claim]:
    width = TURN.width_m
    formula = min_turn_rate_radps(width)
    simulated = min_turn_rate_by_simulation(TURN, x0_m=width / 2.0, samples=6000 if fast else 40000)
    derived = 1.0 / max_turn_radius_m(width)
    rel = abs(simulated - formula) / formula
    return [
        Claim(
            "turn-bound",
            "ch. 8.2, eq. (8.2)",
            "to cover a 90 deg arc from the far right with theta0 = pi/2 the turning rate must "
            "exceed u_min = (sqrt 2 - 1)/(sqrt 2 W) (v = 1)",
            f"W = {width:g} m: eq. (8.2) {formula:.6f} rad/s; largest circle tangent to both "
            f"outer walls through the inner corner, 1/((2 + sqrt 2) W) = {derived:.6f}; "
            f"bisection on integrated arcs (solve_ivp) {simulated:.6f} (relative diff {rel:.1e})",
            verdict(rel < 2e-3 and abs(derived - formula) < 1e-12),
        )
    ]


def studies() -> tuple[Study, ...]:
    """The ``claims`` study: claims of ch. 6-8 without figures."""
    return (Study("claims", "Claims of ch. 6-8 without figures", _claims),)
