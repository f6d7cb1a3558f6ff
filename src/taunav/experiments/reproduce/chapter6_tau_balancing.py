"""Chapter 6, Tau Balancing in a corridor: figs. 6.4-6.6 (Eulerian simulation).

Fig. 6.4 and 6.5 run the law u = k(tau_l - tau_r) of eq. (6.1) below and above the bound
k = 2/(f^3 (1+R)^2) from a few starts; fig. 6.6 compares it with the two-pair law (6.4) and
shows a law that meets the printed condition after (6.5) yet oscillates (erratum E3).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from taunav.experiments.reproduce.figures import new_figure, save_figure
from taunav.experiments.reproduce.params import F_FAR, F_MID, PARAMS_TEXT, R_CORRIDOR_M
from taunav.experiments.reproduce.registry import Claim, Study, verdict
from taunav.experiments.reproduce.trajectories import (
    plot_corridor_plan,
    plot_lateral,
    run_starts,
    start_label,
    trajectory_claim,
)
from taunav.theory.eulerian import count_oscillations, oscillation_horizon_s, simulate
from taunav.theory.stability import TauBalancing, TwoPairTauBalancing

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

__all__ = ["studies"]


def _fmt_pair(pair: tuple[complex, complex]) -> str:
    def one(z: complex) -> str:
        if abs(z.imag) < 1e-15:
            return f"{z.real:.4g}"
        return f"{z.real:.4g}{z.imag:+.4g}j"

    return f"({one(pair[0])}, {one(pair[1])})"


def _fig6_4(out_dir: Path, *, fast: bool) -> list[Claim]:
    return _tau_balancing_figure(
        out_dir, fast=fast, figure_id="fig6.4", gain=0.14, expect_oscillation=True,
        starts=((0.6, 0.0, math.pi / 2), (-0.5, 0.0, math.pi / 2 + 0.35),
                (0.2, 0.0, math.pi / 2 - 0.5)),
    )  # fmt: skip


def _fig6_5(out_dir: Path, *, fast: bool) -> list[Claim]:
    return _tau_balancing_figure(
        out_dir, fast=fast, figure_id="fig6.5", gain=4.0, expect_oscillation=False,
        starts=((0.85, 0.0, math.pi / 2), (-0.8, 0.0, math.pi / 2 + 0.6),
                (0.5, 0.0, math.pi / 2 - 0.7), (-0.3, 0.0, math.pi / 2 - 0.8)),
    )  # fmt: skip


def _tau_balancing_figure(
    out_dir: Path,
    *,
    fast: bool,
    figure_id: str,
    gain: float,
    expect_oscillation: bool,
    starts: Sequence[tuple[float, float, float]],
) -> list[Claim]:
    law = TauBalancing(gain=gain, focal=F_FAR, half_width_m=R_CORRIDOR_M)
    k_star = law.critical_gain()
    horizon = oscillation_horizon_s(law.eigenvalues(), periods=3.0)
    horizon = min(max(horizon, 20.0), 60.0)
    trajs = run_starts(law, starts, horizon_s=horizon, samples=1001 if fast else 4001)
    labelled = [(t, start_label(s)) for t, s in zip(trajs, starts, strict=True)]
    side = "<" if gain < k_star else ">"
    fig = new_figure(
        2,
        title=(
            f"Thesis fig. {figure_id[3:]}: Tau Balancing u = k(tau_l - tau_r), eq. (6.1), "
            f"k = {gain:g} {side} 2/(f^3 (1+R)^2) = {k_star:.3f}"
        ),
        caption=(
            f"Eulerian simulation (solve_ivp, DOP853). Chosen: f = f_f = {F_FAR:.3f} "
            f"(phi = {math.degrees(math.atan(F_FAR)):.1f} deg, default camera far regions), "
            f"R = {R_CORRIDOR_M:g} m, v = 1 m/s; eigenvalues {_fmt_pair(law.eigenvalues())}."
        ),
    )
    ax1, ax2 = fig.subplots(1, 2)
    plot_corridor_plan(ax1, labelled, walls_x_m=(-R_CORRIDOR_M, R_CORRIDOR_M))
    ax1.set_title("trajectories in the corridor")
    plot_lateral(ax2, labelled)
    ax2.set_title("lateral offset from the centre line")
    save_figure(fig, out_dir / f"{figure_id}.png")
    statement = (
        "the vehicle undergoes oscillations reaching the centre line since k < 2/(f^3 (1+R)^2)"
        if expect_oscillation
        else "real negative eigenvalues for k > 2/(f^3 (1+R)^2): no oscillation, and the law "
        "aligns the vehicle even from starts far from the rest point"
    )
    return [
        trajectory_claim(
            claim_id=f"{figure_id}-oscillation",
            source=f"ch. 6.2, fig. {figure_id[3:]}",
            statement=statement,
            trajectories=trajs,
            expect_oscillation=expect_oscillation,
        )
    ]


def _fig6_6(out_dir: Path, *, fast: bool) -> list[Claim]:
    samples = 1001 if fast else 4001
    single = TauBalancing(gain=0.14, focal=F_FAR, half_width_m=R_CORRIDOR_M)
    double = TwoPairTauBalancing(
        gain_far=0.12, gain_mid=0.12, focal_far=F_FAR, focal_mid=F_MID, half_width_m=R_CORRIDOR_M
    )
    start = (0.6, 0.0, math.pi / 2)
    horizon = 45.0
    t_single = simulate(single, start=start, duration_s=horizon, samples=samples)
    t_double = simulate(double, start=start, duration_s=horizon, samples=samples)
    # Erratum E3: the printed condition holds for this law, yet its eigenvalues are complex.
    counter = TwoPairTauBalancing(
        gain_far=5.0, gain_mid=0.03, focal_far=0.2, focal_mid=2.5, half_width_m=1.0
    )
    t_counter = simulate(
        counter, start=(0.3, 0.0, math.pi / 2), duration_s=oscillation_horizon_s(
            counter.eigenvalues(), periods=3.0
        ), samples=samples,
    )  # fmt: skip
    fig = new_figure(
        3,
        title="Thesis fig. 6.6: u = k(tau_l - tau_r), k = 0.14, vs u = k_f(tau_fl - tau_fr) + "
        "k_m(tau_l - tau_r), k_f = k_m = 0.12",
        caption=(
            f"Eulerian simulation. Chosen: {PARAMS_TEXT}, R = {R_CORRIDOR_M:g} m, start "
            f"x0 = 0.6 m, theta0 = 90 deg. (6.1): eigenvalues {_fmt_pair(single.eigenvalues())}; "
            f"(6.4): {_fmt_pair(double.eigenvalues())}. Right: erratum E3, a law meeting the "
            f"printed condition of (6.4) that still oscillates: f_f = 0.2, f_m = 2.5, "
            f"k_f = 5, k_m = 0.03, R = 1, eigenvalues {_fmt_pair(counter.eigenvalues())}."
        ),
        width_in=4.8,
    )
    ax1, ax2, ax3 = fig.subplots(1, 3)
    pairs = [(t_single, "(6.1), k = 0.14"), (t_double, "(6.4), k_f = k_m = 0.12")]
    plot_corridor_plan(ax1, pairs, walls_x_m=(-R_CORRIDOR_M, R_CORRIDOR_M))
    ax1.set_title("trajectories")
    plot_lateral(ax2, pairs)
    ax2.set_title("lateral offset")
    plot_lateral(ax3, [(t_counter, "printed condition holds")])
    ax3.set_title("erratum E3: oscillates anyway")
    save_figure(fig, out_dir / "fig6.6.png")
    n_single, n_double, n_counter = (count_oscillations(t) for t in (t_single, t_double, t_counter))
    s3 = counter.gain_far * counter.focal_far**3 + counter.gain_mid * counter.focal_mid**3
    return [
        Claim(
            "fig6.6-comparison",
            "ch. 6.2, fig. 6.6",
            "the vehicle oscillates with u = k(tau_l - tau_r), k = 0.14, while a smoother "
            "behaviour is obtained with (6.4), k_f = k_m = 0.12 < k",
            f"crossings of the centre line: (6.1) {n_single}, (6.4) {n_double}; "
            f"(6.4) meets the derived condition: {double.no_oscillation()}",
            verdict(n_single >= 2 and n_double <= 1 and double.no_oscillation()),
        ),
        Claim(
            "fig6.6-printed-condition-counterexample",
            "ch. 6.1, condition after (6.5)",
            "if (f_f^3 k_f + f_m^3 k_m) > 2/(1+R)^2 the eigenvalues are real and negative: "
            "no oscillation",
            f"f_f = 0.2, f_m = 2.5, k_f = 5, k_m = 0.03, R = 1: f_f^3 k_f + f_m^3 k_m = "
            f"{s3:.4f} > 2/(1+R)^2 = 0.5, yet eigenvalues {_fmt_pair(counter.eigenvalues())} "
            f"and the simulated trajectory crosses x = 0 {n_counter} times",
            verdict(n_counter <= 1),
            corrected=(
                f"derived condition (1+R)^2 (k_f f_f^2 + k_m f_m^2)^2 > 2 (k_f f_f + k_m f_m) "
                f"is {counter.no_oscillation()}: predicts oscillation, simulated "
                f"{n_counter} crossings"
            ),
            corrected_verdict=verdict(not counter.no_oscillation() and n_counter >= 2),
            erratum="E3",
        ),
    ]


def studies() -> tuple[Study, ...]:
    """The studies of chapter 6: figs. 6.4, 6.5 and 6.6."""
    return (
        Study("fig6.4", "Thesis fig. 6.4: Tau Balancing (6.1), k below the bound",
              _fig6_4, ("fig6.4.png",)),
        Study("fig6.5", "Thesis fig. 6.5: Tau Balancing (6.1), k above the bound",
              _fig6_5, ("fig6.5.png",)),
        Study("fig6.6", "Thesis fig. 6.6: (6.1) with k = 0.14 vs (6.4) with 0.12",
              _fig6_6, ("fig6.6.png",)),
    )  # fmt: skip
