"""Eulerian trajectories shared by the studies of ch. 6 and 7: run, draw, judge oscillation.

The laws are simulated with :func:`taunav.theory.eulerian.simulate` (solve_ivp, DOP853) from a
few starts; the plan view and the lateral offset are drawn on matplotlib axes; a trajectory
"oscillates" when it crosses its rest line at least twice.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.experiments.reproduce.registry import Claim, verdict
from taunav.theory.eulerian import ExitReason, Trajectory, count_oscillations, simulate

if TYPE_CHECKING:
    from collections.abc import Sequence

    from taunav.theory.stability import PlanarLaw

__all__ = [
    "plot_corridor_plan",
    "plot_lateral",
    "run_starts",
    "start_label",
    "trajectory_claim",
]


def plot_corridor_plan(
    ax: Any, trajectories: Sequence[tuple[Trajectory, str]], *, walls_x_m: Sequence[float]
) -> None:
    """Draw labelled trajectories in plan (y along, x across), the walls and the rest lines."""
    y_max = max(float(np.max(t.y_m)) for t, _ in trajectories)
    y_min = min(0.0, *(float(np.min(t.y_m)) for t, _ in trajectories))
    for wall in walls_x_m:
        ax.plot([y_min, y_max], [wall, wall], color="black", linewidth=3)
    for traj, label in trajectories:
        (line,) = ax.plot(traj.y_m, traj.x_m, linewidth=1.6, label=label)
        ax.plot(traj.y_m[0], traj.x_m[0], "o", color=line.get_color(), markersize=4)
    rests = sorted({round(t.rest_x_m, 9) for t, _ in trajectories})
    for rest in rests:
        ax.axhline(rest, color="grey", linestyle="--", linewidth=0.8)
    ax.set_xlabel("y, along the wall [m]")
    ax.set_ylabel("x, across [m]")
    ax.grid(visible=True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def plot_lateral(ax: Any, trajectories: Sequence[tuple[Trajectory, str]]) -> None:
    """Draw each trajectory's offset from its rest line against time."""
    for traj, label in trajectories:
        ax.plot(traj.t_s, traj.x_m - traj.rest_x_m, linewidth=1.4, label=label)
    ax.axhline(0.0, color="grey", linestyle="--", linewidth=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("x - x_rest [m]")
    ax.grid(visible=True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def run_starts(
    law: PlanarLaw,
    starts: Sequence[tuple[float, float, float]],
    *,
    horizon_s: float,
    samples: int,
) -> list[Trajectory]:
    """Simulate ``law`` from each start (x, y, theta) for ``horizon_s``."""
    return [simulate(law, start=s, duration_s=horizon_s, samples=samples) for s in starts]


def start_label(start: tuple[float, float, float]) -> str:
    """Legend label of a start: its x and heading."""
    return f"x0={start[0]:.2g} m, theta0={math.degrees(start[2]):.0f} deg"


def trajectory_claim(
    *,
    claim_id: str,
    source: str,
    statement: str,
    trajectories: Sequence[Trajectory],
    expect_oscillation: bool,
) -> Claim:
    """A claim: no trajectory leaves the domain, each oscillates as expected."""
    counts = [count_oscillations(t) for t in trajectories]
    exits = sum(t.exit_reason is ExitReason.LEFT_DOMAIN for t in trajectories)
    final = max(abs(float(t.x_m[-1]) - t.rest_x_m) for t in trajectories)
    oscillating = [n >= 2 for n in counts]
    ok = exits == 0 and all(o == expect_oscillation for o in oscillating)
    measured = (
        f"crossings of x_rest per trajectory {counts} (oscillation = at least 2); "
        f"{exits} left the domain; largest final |x - x_rest| = {final:.2g} m"
    )
    return Claim(claim_id, source, statement, measured, verdict(ok))
