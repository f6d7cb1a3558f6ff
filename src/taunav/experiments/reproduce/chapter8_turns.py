"""Chapter 8, turns: fig. 8.6, where a 90 degree left turn of constant rate can start.

A point vehicle at v = 1 m/s in the bundled L turn turns at a constant rate until heading 180
degrees, then drives straight; the start region for theta0 = 72 degrees and the smallest
admissible rate of each start are computed on a grid and checked against integrated arcs.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from taunav.experiments.reproduce.figures import new_figure, save_figure
from taunav.experiments.reproduce.params import TURN
from taunav.experiments.reproduce.registry import Claim, Study, verdict
from taunav.theory.turns import (
    TurnOutcome,
    TurnRegion,
    arc_clears,
    arc_outcome,
    min_turn_rate_radps,
    simulate_arc,
    turn_rate_range,
    turn_start_region,
)

if TYPE_CHECKING:
    from pathlib import Path

__all__ = ["studies"]

#: Start heights of fig. 8.6: the vertical corridor before the corner.
_TURN_Y_SPAN_M = (TURN.corner_y_m - 4.0 * TURN.width_m, TURN.corner_y_m)


def _fig8_6(out_dir: Path, *, fast: bool) -> list[Claim]:
    theta0 = math.radians(72.0)
    region = turn_start_region(
        TURN, theta0_rad=theta0, nx=24 if fast else 60, ny=36 if fast else 100,
        grid=120 if fast else 300, y_span_m=_TURN_Y_SPAN_M,
    )  # fmt: skip
    half = TURN.width_m / 2.0
    fig = new_figure(
        2,
        title="Thesis fig. 8.6: where a 90 deg left turn can start, theta0 = 72 deg",
        caption=(
            f"Point vehicle, v = 1 m/s, constant turn rate until heading 180 deg, then straight. "
            f"Chosen: corridor width W = {TURN.width_m:g} m, inner corner at "
            f"(-W/2, {TURN.corner_y_m:g}) (bundled l-turn world), starts before the corner "
            f"(y0 < Y0). Left: start region (shaded) "
            f"and arcs at the smallest admissible rate from starts on x0 = 0; right: that "
            f"smallest rate. Eq. (8.2) bound for theta0 = 90 deg: "
            f"{min_turn_rate_radps(TURN.width_m):.4f} rad/s."
        ),
        width_in=4.6,
    )
    ax1, ax2 = fig.subplots(1, 2)
    inner, outer = TURN.walls_xy()
    for ax in (ax1, ax2):
        ax.plot(inner[0], inner[1], color="black", linewidth=2.5)
        ax.plot(outer[0], outer[1], color="black", linewidth=2.5)
        ax.set_aspect("equal")
        ax.set_xlim(-half - 2.5 * TURN.width_m, half + 0.3)
        ax.set_ylim(TURN.corner_y_m - 4.2 * TURN.width_m, TURN.outer_y_m + 0.3)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    ax1.contourf(
        region.x_m, region.y_m, region.feasible.astype(float), levels=[0.5, 1.5], colors=["#9ecae1"]
    )
    column = int(np.argmin(np.abs(region.x_m)))
    feasible_rows = np.nonzero(region.feasible[:, column])[0]
    picks = (
        feasible_rows[np.linspace(0, feasible_rows.size - 1, 4).astype(int)]
        if feasible_rows.size
        else []
    )
    for row in picks:
        start = (float(region.x_m[column]), float(region.y_m[row]), theta0)
        rate = float(region.min_turn_rate_radps[row, column]) * 1.001
        path = simulate_arc(TURN, start=start, turn_rate_radps=rate, samples=800)
        ax1.plot(path.x_m, path.y_m, linewidth=1.2, label=f"y0 = {start[1]:.2f} m, u = {rate:.3f}")
        ax1.plot(start[0], start[1], "o", markersize=3, color="black")
    ax1.legend(fontsize=7, loc="lower left")
    ax1.set_title("start region and arcs")
    shown = np.where(region.feasible, region.min_turn_rate_radps, np.nan)
    from matplotlib.colors import LogNorm  # noqa: PLC0415  (heavy; only when drawing)

    mesh = ax2.pcolormesh(
        region.x_m, region.y_m, shown, shading="auto", cmap="viridis", norm=LogNorm()
    )
    fig.colorbar(mesh, ax=ax2, label="minimum constant turn rate u [rad/s]")
    ax2.set_title("minimum constant turn rate")
    save_figure(fig, out_dir / "fig8.6.png")
    return _fig8_6_claims(region, feasible_rows, fast=fast)


def _fig8_6_claims(region: TurnRegion, feasible_rows: np.ndarray, *, fast: bool) -> list[Claim]:
    theta0 = region.theta0_rad
    half = TURN.width_m / 2.0
    # Claim: analytic clearance test against integrated arcs at random region points.
    rng = np.random.default_rng(86)
    trials = 40 if fast else 200
    mismatches = 0
    for _ in range(trials):
        start = (
            float(rng.uniform(-0.98 * half, 0.98 * half)),
            float(rng.uniform(*_TURN_Y_SPAN_M)),
            theta0,
        )
        rate = float(rng.uniform(0.1, 3.0))
        analytic = arc_clears(TURN, start=start, turn_rate_radps=rate)
        simulated = simulate_arc(TURN, start=start, turn_rate_radps=rate, samples=1500).cleared
        mismatches += int(analytic != simulated)
    # Claim: too soon hits the inner wall, too late the outer wall (at a fixed rate).
    x0 = 0.0
    mid_y = float(region.y_m[feasible_rows[feasible_rows.size // 2]]) if feasible_rows.size else 0.0
    rates = turn_rate_range(TURN, start=(x0, mid_y, theta0))
    timing_ok = False
    timing_text = "no feasible start on x0 = 0"
    if rates is not None:
        rate = math.sqrt(rates[0] * rates[1])
        ys = np.linspace(TURN.corner_y_m - 4.0 * TURN.width_m, TURN.outer_y_m - 1e-3, 4000)
        outcomes = [
            arc_outcome(TURN, start=(x0, float(y), theta0), turn_rate_radps=rate) for y in ys
        ]
        ok_idx = [i for i, o in enumerate(outcomes) if o is TurnOutcome.CLEARS]
        before = {o.value for o in outcomes[: ok_idx[0]]} if ok_idx else set()
        after = {o.value for o in outcomes[ok_idx[-1] + 1 :]} if ok_idx else set()
        timing_ok = bool(ok_idx) and before == {"inner_wall"} and after == {"outer_wall"}
        timing_text = (
            f"x0 = 0, u = {rate:.3f} rad/s: turning clears for y0 in "
            f"[{ys[ok_idx[0]]:.2f}, {ys[ok_idx[-1]]:.2f}] m; earlier starts meet {sorted(before)},"
            f" later ones {sorted(after)}"
        )
    area = float(region.feasible.mean()) * TURN.width_m * float(np.ptp(region.y_m))
    return [
        Claim(
            "fig8.6-timing",
            "ch. 8.2, fig. 8.6",
            "turning too soon hits the left wall of the vertical segment, turning too late the "
            "right wall of the horizontal segment",
            timing_text,
            verdict(timing_ok),
        ),
        Claim(
            "fig8.6-region",
            "ch. 8.2, fig. 8.6 (right)",
            "for theta0 = 72 deg there is an area from which a turn of constant curvature can "
            "start, each point with a minimum curvature",
            f"region of about {area:.2f} m^2 on the grid; minimum rate ranges "
            f"{float(region.min_turn_rate_radps[region.feasible].min()):.3f}-"
            f"{float(region.min_turn_rate_radps[region.feasible].max()):.3f} rad/s; analytic "
            f"clearance vs integrated arcs: {trials - mismatches}/{trials} agree",
            verdict(bool(region.feasible.any()) and mismatches == 0),
        ),
    ]


def studies() -> tuple[Study, ...]:
    """The study of chapter 8: fig. 8.6."""
    return (
        Study("fig8.6", "Thesis fig. 8.6: start region of a 90 deg turn, theta0 = 72 deg",
              _fig8_6, ("fig8.6.png",)),
    )  # fmt: skip
