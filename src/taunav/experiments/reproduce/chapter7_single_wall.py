"""Chapter 7, Single Wall: figs. 7.4 and 7.5 (Eulerian simulation).

The law u = -k(tau_r - c) of ch. 7.3 with the wall at x = R, on both sides of the bound
k* = 4/(f c^2): fig. 7.4 with c = 1.8 s from a few starts, fig. 7.5 with c = tau_r(t0) from the
start (1, 0, 2 pi/3).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from taunav.experiments.reproduce.figures import new_figure, save_figure
from taunav.experiments.reproduce.params import F_FAR, R_WALL_M
from taunav.experiments.reproduce.registry import Claim, Study
from taunav.experiments.reproduce.trajectories import (
    plot_corridor_plan,
    run_starts,
    start_label,
    trajectory_claim,
)
from taunav.theory.corridor import tau_right_s
from taunav.theory.eulerian import Trajectory, oscillation_horizon_s
from taunav.theory.stability import SingleWall

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

__all__ = ["studies"]


def _single_wall_panels(
    out_dir: Path,
    *,
    figure_id: str,
    title: str,
    caption: str,
    laws: Sequence[SingleWall],
    starts: Sequence[tuple[float, float, float]],
    samples: int,
) -> list[list[Trajectory]]:
    fig = new_figure(len(laws), title=title, caption=caption)
    axes = fig.subplots(1, len(laws))
    runs: list[list[Trajectory]] = []
    for ax, law in zip(np.atleast_1d(axes), laws, strict=True):
        horizon = min(max(oscillation_horizon_s(law.eigenvalues(), periods=3.0), 20.0), 80.0)
        trajs = run_starts(law, starts, horizon_s=horizon, samples=samples)
        runs.append(trajs)
        labelled = [(t, start_label(s)) for t, s in zip(trajs, starts, strict=True)]
        plot_corridor_plan(ax, labelled, walls_x_m=(law.wall_distance_m,))
        relation = ">" if law.no_oscillation() else "<"
        ax.set_title(f"k = {law.gain:.3g} {relation} 4/(f c^2) = {law.critical_gain():.3g}")
    save_figure(fig, out_dir / f"{figure_id}.png")
    return runs


def _fig7_4(out_dir: Path, *, fast: bool) -> list[Claim]:
    setpoint = 1.8
    base = SingleWall(gain=1.0, setpoint_s=setpoint, focal=F_FAR, wall_distance_m=R_WALL_M)
    k_star = base.critical_gain()
    laws = [
        SingleWall(gain=3.0 * k_star, setpoint_s=setpoint, focal=F_FAR, wall_distance_m=R_WALL_M),
        SingleWall(gain=0.3 * k_star, setpoint_s=setpoint, focal=F_FAR, wall_distance_m=R_WALL_M),
    ]
    starts = ((0.0, 0.0, math.pi / 2), (-0.4, 0.0, math.pi / 2 + 0.3),
              (1.5, 0.0, math.pi / 2 - 0.3), (-0.6, 0.0, math.pi / 2 - 0.2))  # fmt: skip
    x_rest = base.rest_point()[0]
    runs = _single_wall_panels(
        out_dir,
        figure_id="fig7.4",
        title="Thesis fig. 7.4: Single Wall u = -k(tau_r - c), c = 1.8 s",
        caption=(
            f"Eulerian simulation. Chosen: f = f_f = {F_FAR:.3f} (far-right region of the default "
            f"camera), wall at x = R = {R_WALL_M:g} m, v = 1 m/s; rest line x = (f + fR - c)/f = "
            f"{x_rest:.3f} m. Left k = 3 k*, right k = 0.3 k*, k* = 4/(f c^2)."
        ),
        laws=laws,
        starts=starts,
        samples=1001 if fast else 4001,
    )
    return [
        trajectory_claim(
            claim_id="fig7.4-left",
            source="ch. 7.3, fig. 7.4 (left)",
            statement="k > 4/(f c^2): no oscillations; the vehicle approaches a straight path "
            "parallel to the wall",
            trajectories=runs[0],
            expect_oscillation=False,
        ),
        trajectory_claim(
            claim_id="fig7.4-right",
            source="ch. 7.3, fig. 7.4 (right)",
            statement="k < 4/(f c^2): the system undergoes oscillations but still approaches a "
            "path parallel to the wall",
            trajectories=runs[1],
            expect_oscillation=True,
        ),
    ]


def _fig7_5(out_dir: Path, *, fast: bool) -> list[Claim]:
    start = (1.0, 0.0, 2.0 * math.pi / 3.0)
    setpoint = tau_right_s(start[0], start[2], half_width_m=R_WALL_M, focal=F_FAR)
    base = SingleWall(gain=1.0, setpoint_s=setpoint, focal=F_FAR, wall_distance_m=R_WALL_M)
    k_star = base.critical_gain()
    laws = [
        SingleWall(gain=3.0 * k_star, setpoint_s=setpoint, focal=F_FAR, wall_distance_m=R_WALL_M),
        SingleWall(gain=0.3 * k_star, setpoint_s=setpoint, focal=F_FAR, wall_distance_m=R_WALL_M),
    ]
    x_rest = base.rest_point()[0]
    runs = _single_wall_panels(
        out_dir,
        figure_id="fig7.5",
        title="Thesis fig. 7.5: Single Wall with c = tau(t0), start (1, 0, 2 pi/3)",
        caption=(
            f"Eulerian simulation. Chosen: f = f_f = {F_FAR:.3f}, wall at x = R = {R_WALL_M:g} m, "
            f"v = 1 m/s; c = tau_r(t0) = {setpoint:.3f} s, rest line x = {x_rest:.3f} m. "
            "Left k = 3 k*, right k = 0.3 k*, k* = 4/(f c^2)."
        ),
        laws=laws,
        starts=(start,),
        samples=1001 if fast else 4001,
    )
    return [
        trajectory_claim(
            claim_id="fig7.5-left",
            source="ch. 7.3, fig. 7.5 (left)",
            statement="c = tau(t0), k > 4/(f c^2): real negative eigenvalues, no oscillation",
            trajectories=runs[0],
            expect_oscillation=False,
        ),
        trajectory_claim(
            claim_id="fig7.5-right",
            source="ch. 7.3, fig. 7.5 (right)",
            statement="c = tau(t0), k < 4/(f c^2) (printed 4/(t c^2)): complex eigenvalues, "
            "oscillations",
            trajectories=runs[1],
            expect_oscillation=True,
        ),
    ]


def studies() -> tuple[Study, ...]:
    """The studies of chapter 7: figs. 7.4 and 7.5."""
    return (
        Study("fig7.4", "Thesis fig. 7.4: Single Wall, c = 1.8, both sides of the bound",
              _fig7_4, ("fig7.4.png",)),
        Study("fig7.5", "Thesis fig. 7.5: Single Wall, c = tau(t0)", _fig7_5, ("fig7.5.png",)),
    )  # fmt: skip
