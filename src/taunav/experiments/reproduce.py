"""Regenerate the thesis's figures and check its claims: ``taunav reproduce``.

A :class:`Registry` maps study ids (``fig6.4``, ``figA.5``, ``claims``, ...) to functions
``run(out_dir, *, fast) -> list[Claim]`` that write their figure(s) into ``out_dir`` and return
the claims they checked. :func:`reproduce` runs a selection and writes ``REPORT.md``: for every
claim, what the thesis states, what was measured, and whether they agree, both as printed and
after the errata of ``ERRATA.md``.

The Eulerian studies of ch. 6-8 and appendix A and the Lagrangian ones of ch. 3.2.1 and appendix A
(``taunav.experiments.lagrangian``) are built in (:func:`default_registry`).
More studies plug in with ``default_registry().with_study(Study(...))``; the registry is an
immutable value, so nothing is registered by import side effects.

Where the thesis does not print its parameters, values consistent with its figures are chosen and
stated in each figure's caption and in the report: the eye's focal lengths come from the default
camera (122 degree hFOV) and the default region layout (far regions centred at 3/4 of the
half-width, inner regions at 1/3), and lengths from the bundled worlds (corridor half-width 1 m,
L turn of width 2 m).

Figures are drawn with matplotlib's object API on the Agg canvas (no pyplot state), and every
file is written to a temporary file in the same directory and moved into place.
"""

from __future__ import annotations

import io
import itertools
import math
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from taunav.errors import ConfigError
from taunav.io.atomic import write_bytes_atomic
from taunav.theory import checks
from taunav.theory.corridor import WallSide, focal_from_image_fraction, tau_right_s
from taunav.theory.density import (
    ControlLaw,
    WorstCase,
    WrongMatchModel,
    control_error,
    monte_carlo_control_error,
    optimal_feature_count,
)
from taunav.theory.eulerian import (
    ExitReason,
    Trajectory,
    count_oscillations,
    oscillation_horizon_s,
    simulate,
    simulate_sample_and_hold,
)
from taunav.theory.stability import (
    SingleWall,
    TauBalancing,
    TwoPairTauBalancing,
    contraction_gain_limit,
    find_rest_points,
    hold_map,
    hold_map_derivative,
    hold_map_derivative_printed,
    hold_map_lipschitz,
    jacobian_numeric,
)
from taunav.theory.turns import (
    LTurn,
    TurnOutcome,
    TurnRegion,
    arc_clears,
    arc_outcome,
    max_turn_radius_m,
    min_turn_rate_by_simulation,
    min_turn_rate_radps,
    simulate_arc,
    turn_rate_range,
    turn_start_region,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    from taunav.theory.stability import PlanarLaw

__all__ = [
    "Claim",
    "Registry",
    "Study",
    "StudyFunction",
    "StudyResult",
    "Verdict",
    "default_registry",
    "render_report",
    "reproduce",
    "run_studies",
    "write_report",
]

#: Selector for every registered study.
ALL = "all"


class Verdict(Enum):
    """Whether a measurement supports a statement of the thesis."""

    AGREE = "agree"
    DISAGREE = "disagree"


@dataclass(frozen=True)
class Claim:
    """One checked statement of the thesis.

    Attributes:
        claim_id: Short unique id, e.g. ``eig-6.5``.
        source: Where the thesis states it, e.g. ``ch. 6.1, eq. (6.5)``.
        statement: What the thesis states (as printed).
        measured: What was measured, with numbers.
        verdict: Whether the printed statement agrees with the measurement.
        corrected: The measurement after the errata, when the printed form disagrees.
        corrected_verdict: Verdict of the corrected form (set together with ``corrected``).
        erratum: ERRATA.md entry id, e.g. ``E2``.
    """

    claim_id: str
    source: str
    statement: str
    measured: str
    verdict: Verdict
    corrected: str = ""
    corrected_verdict: Verdict | None = None
    erratum: str = ""

    def __post_init__(self) -> None:
        for name in ("claim_id", "source", "statement", "measured"):
            if not getattr(self, name):
                msg = f"Claim.{name}: expected a non-empty string"
                raise ConfigError(msg)
        if bool(self.corrected) != (self.corrected_verdict is not None):
            msg = f"Claim {self.claim_id}: corrected and corrected_verdict go together"
            raise ConfigError(msg)

    @property
    def final_verdict(self) -> Verdict:
        """The verdict after errata (the printed one when there is no correction)."""
        return self.corrected_verdict or self.verdict


class StudyFunction(Protocol):
    """Runs a study: writes its figures into ``out_dir`` and returns the claims it checked."""

    def __call__(self, out_dir: Path, *, fast: bool) -> list[Claim]:
        """Run the study."""
        ...


@dataclass(frozen=True)
class Study:
    """A registered figure or claims study.

    Attributes:
        study_id: Id on the command line, e.g. ``fig6.4``.
        title: What it reproduces, e.g. ``Thesis fig. 6.4: ...``.
        run: The function.
        figures: File names it writes into the output directory.
    """

    study_id: str
    title: str
    run: StudyFunction
    figures: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.study_id or self.study_id == ALL or any(c.isspace() for c in self.study_id):
            msg = f"Study.study_id: expected a non-empty id without spaces, not {ALL!r}"
            raise ConfigError(msg)


@dataclass(frozen=True)
class Registry:
    """An immutable, ordered collection of studies."""

    studies: tuple[Study, ...] = ()

    def __post_init__(self) -> None:
        ids = [s.study_id for s in self.studies]
        duplicates = sorted({i for i in ids if ids.count(i) > 1})
        if duplicates:
            msg = f"Registry: duplicate study ids {duplicates}"
            raise ConfigError(msg)

    def ids(self) -> tuple[str, ...]:
        """Registered ids, in order."""
        return tuple(s.study_id for s in self.studies)

    def with_study(self, study: Study) -> Registry:
        """A new registry with ``study`` appended.

        Raises:
            ConfigError: If its id is already registered.
        """
        return Registry((*self.studies, study))

    def resolve(self, selection: Sequence[str]) -> tuple[Study, ...]:
        """Studies for a selection of ids (``all`` = every study), in registry order.

        Raises:
            ConfigError: Naming the unknown ids and listing the valid ones.
        """
        wanted = set(selection) if selection else {ALL}
        unknown = sorted(wanted - set(self.ids()) - {ALL})
        if unknown:
            valid = ", ".join((ALL, *self.ids()))
            msg = f"unknown figure id {', '.join(unknown)}; valid ids: {valid}"
            raise ConfigError(msg)
        if ALL in wanted:
            return self.studies
        return tuple(s for s in self.studies if s.study_id in wanted)


@dataclass(frozen=True)
class StudyResult:
    """The outcome of one study run.

    Attributes:
        study: The study.
        claims: The claims it checked.
        files: Paths it wrote.
    """

    study: Study
    claims: tuple[Claim, ...]
    files: tuple[Path, ...] = field(default=())


# --- Files --------------------------------------------------------------------------------------


def _write_atomic(path: Path, data: bytes) -> None:
    write_bytes_atomic(path, data)


def _save_figure(fig: Any, path: Path) -> None:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    _write_atomic(path, buffer.getvalue())


def _new_figure(ncols: int, *, title: str, caption: str, width_in: float = 5.2) -> Any:
    from matplotlib.figure import Figure  # noqa: PLC0415  (heavy; only when drawing)

    fig = Figure(figsize=(width_in * ncols, 4.6), layout="constrained")
    fig.suptitle(title, fontsize=12)
    fig.supxlabel(caption, fontsize=8, wrap=True)
    return fig


# --- Parameters ---------------------------------------------------------------------------------

#: Focal of the far-region eye: default camera (122 deg hFOV), far regions centred at 3/4 of the
#: half-width (x 0-3/12 of the image) -> phi_1 = 36.5 deg.
F_FAR = focal_from_image_fraction(hfov_deg=122.0, image_fraction=0.75)
#: Focal of the inner-region eye: inner regions centred at 1/3 of the half-width -> phi_2 = 59 deg.
F_MID = focal_from_image_fraction(hfov_deg=122.0, image_fraction=1.0 / 3.0)
#: Corridor half-width of the bundled corridor worlds.
R_CORRIDOR_M = 1.0
#: Distance of the single wall from the origin in figs. 7.4-7.5 (fig. 7.5 starts at x = 1).
R_WALL_M = 2.0
#: The L turn of the bundled l-turn world.
TURN = LTurn(width_m=2.0, corner_y_m=10.0)
#: Start heights of fig. 8.6: the vertical corridor before the corner.
_TURN_Y_SPAN_M = (TURN.corner_y_m - 4.0 * TURN.width_m, TURN.corner_y_m)

_PARAMS_TEXT = (
    f"f_f = tan(phi_1) = {F_FAR:.3f} (phi_1 = {math.degrees(math.atan(F_FAR)):.1f} deg), "
    f"f_m = tan(phi_2) = {F_MID:.3f} (phi_2 = {math.degrees(math.atan(F_MID)):.1f} deg), "
    f"v = 1 m/s"
)


def _fmt(value: float) -> str:
    return f"{value:.3g}"


def _fmt_pair(pair: tuple[complex, complex]) -> str:
    def one(z: complex) -> str:
        if abs(z.imag) < 1e-15:
            return f"{z.real:.4g}"
        return f"{z.real:.4g}{z.imag:+.4g}j"

    return f"({one(pair[0])}, {one(pair[1])})"


def _verdict(ok: bool) -> Verdict:  # noqa: FBT001  (a predicate turned into a verdict)
    return Verdict.AGREE if ok else Verdict.DISAGREE


# --- Drawing helpers ----------------------------------------------------------------------------


def _plot_corridor_plan(
    ax: Any, trajectories: Sequence[tuple[Trajectory, str]], *, walls_x_m: Sequence[float]
) -> None:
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


def _plot_lateral(ax: Any, trajectories: Sequence[tuple[Trajectory, str]]) -> None:
    for traj, label in trajectories:
        ax.plot(traj.t_s, traj.x_m - traj.rest_x_m, linewidth=1.4, label=label)
    ax.axhline(0.0, color="grey", linestyle="--", linewidth=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("x - x_rest [m]")
    ax.grid(visible=True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def _run_starts(
    law: PlanarLaw,
    starts: Sequence[tuple[float, float, float]],
    *,
    horizon_s: float,
    samples: int,
) -> list[Trajectory]:
    return [simulate(law, start=s, duration_s=horizon_s, samples=samples) for s in starts]


def _start_label(start: tuple[float, float, float]) -> str:
    return f"x0={start[0]:.2g} m, theta0={math.degrees(start[2]):.0f} deg"


def _trajectory_claim(
    *,
    claim_id: str,
    source: str,
    statement: str,
    trajectories: Sequence[Trajectory],
    expect_oscillation: bool,
) -> Claim:
    counts = [count_oscillations(t) for t in trajectories]
    exits = sum(t.exit_reason is ExitReason.LEFT_DOMAIN for t in trajectories)
    final = max(abs(float(t.x_m[-1]) - t.rest_x_m) for t in trajectories)
    oscillating = [n >= 2 for n in counts]
    ok = exits == 0 and all(o == expect_oscillation for o in oscillating)
    measured = (
        f"crossings of x_rest per trajectory {counts} (oscillation = at least 2); "
        f"{exits} left the domain; largest final |x - x_rest| = {final:.2g} m"
    )
    return Claim(claim_id, source, statement, measured, _verdict(ok))


# --- Studies: chapter 6 -------------------------------------------------------------------------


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
    trajs = _run_starts(law, starts, horizon_s=horizon, samples=1001 if fast else 4001)
    labelled = [(t, _start_label(s)) for t, s in zip(trajs, starts, strict=True)]
    side = "<" if gain < k_star else ">"
    fig = _new_figure(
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
    _plot_corridor_plan(ax1, labelled, walls_x_m=(-R_CORRIDOR_M, R_CORRIDOR_M))
    ax1.set_title("trajectories in the corridor")
    _plot_lateral(ax2, labelled)
    ax2.set_title("lateral offset from the centre line")
    _save_figure(fig, out_dir / f"{figure_id}.png")
    statement = (
        "the vehicle undergoes oscillations reaching the centre line since k < 2/(f^3 (1+R)^2)"
        if expect_oscillation
        else "real negative eigenvalues for k > 2/(f^3 (1+R)^2): no oscillation, and the law "
        "aligns the vehicle even from starts far from the rest point"
    )
    return [
        _trajectory_claim(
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
    fig = _new_figure(
        3,
        title="Thesis fig. 6.6: u = k(tau_l - tau_r), k = 0.14, vs u = k_f(tau_fl - tau_fr) + "
        "k_m(tau_l - tau_r), k_f = k_m = 0.12",
        caption=(
            f"Eulerian simulation. Chosen: {_PARAMS_TEXT}, R = {R_CORRIDOR_M:g} m, start "
            f"x0 = 0.6 m, theta0 = 90 deg. (6.1): eigenvalues {_fmt_pair(single.eigenvalues())}; "
            f"(6.4): {_fmt_pair(double.eigenvalues())}. Right: erratum E3, a law meeting the "
            f"printed condition of (6.4) that still oscillates: f_f = 0.2, f_m = 2.5, "
            f"k_f = 5, k_m = 0.03, R = 1, eigenvalues {_fmt_pair(counter.eigenvalues())}."
        ),
        width_in=4.8,
    )
    ax1, ax2, ax3 = fig.subplots(1, 3)
    pairs = [(t_single, "(6.1), k = 0.14"), (t_double, "(6.4), k_f = k_m = 0.12")]
    _plot_corridor_plan(ax1, pairs, walls_x_m=(-R_CORRIDOR_M, R_CORRIDOR_M))
    ax1.set_title("trajectories")
    _plot_lateral(ax2, pairs)
    ax2.set_title("lateral offset")
    _plot_lateral(ax3, [(t_counter, "printed condition holds")])
    ax3.set_title("erratum E3: oscillates anyway")
    _save_figure(fig, out_dir / "fig6.6.png")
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
            _verdict(n_single >= 2 and n_double <= 1 and double.no_oscillation()),
        ),
        Claim(
            "fig6.6-printed-condition-counterexample",
            "ch. 6.1, condition after (6.5)",
            "if (f_f^3 k_f + f_m^3 k_m) > 2/(1+R)^2 the eigenvalues are real and negative: "
            "no oscillation",
            f"f_f = 0.2, f_m = 2.5, k_f = 5, k_m = 0.03, R = 1: f_f^3 k_f + f_m^3 k_m = "
            f"{s3:.4f} > 2/(1+R)^2 = 0.5, yet eigenvalues {_fmt_pair(counter.eigenvalues())} "
            f"and the simulated trajectory crosses x = 0 {n_counter} times",
            _verdict(n_counter <= 1),
            corrected=(
                f"derived condition (1+R)^2 (k_f f_f^2 + k_m f_m^2)^2 > 2 (k_f f_f + k_m f_m) "
                f"is {counter.no_oscillation()}: predicts oscillation, simulated "
                f"{n_counter} crossings"
            ),
            corrected_verdict=_verdict(not counter.no_oscillation() and n_counter >= 2),
            erratum="E3",
        ),
    ]


# --- Studies: chapter 7 -------------------------------------------------------------------------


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
    fig = _new_figure(len(laws), title=title, caption=caption)
    axes = fig.subplots(1, len(laws))
    runs: list[list[Trajectory]] = []
    for ax, law in zip(np.atleast_1d(axes), laws, strict=True):
        horizon = min(max(oscillation_horizon_s(law.eigenvalues(), periods=3.0), 20.0), 80.0)
        trajs = _run_starts(law, starts, horizon_s=horizon, samples=samples)
        runs.append(trajs)
        labelled = [(t, _start_label(s)) for t, s in zip(trajs, starts, strict=True)]
        _plot_corridor_plan(ax, labelled, walls_x_m=(law.wall_distance_m,))
        relation = ">" if law.no_oscillation() else "<"
        ax.set_title(f"k = {law.gain:.3g} {relation} 4/(f c^2) = {law.critical_gain():.3g}")
    _save_figure(fig, out_dir / f"{figure_id}.png")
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
        _trajectory_claim(
            claim_id="fig7.4-left",
            source="ch. 7.3, fig. 7.4 (left)",
            statement="k > 4/(f c^2): no oscillations; the vehicle approaches a straight path "
            "parallel to the wall",
            trajectories=runs[0],
            expect_oscillation=False,
        ),
        _trajectory_claim(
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
        _trajectory_claim(
            claim_id="fig7.5-left",
            source="ch. 7.3, fig. 7.5 (left)",
            statement="c = tau(t0), k > 4/(f c^2): real negative eigenvalues, no oscillation",
            trajectories=runs[0],
            expect_oscillation=False,
        ),
        _trajectory_claim(
            claim_id="fig7.5-right",
            source="ch. 7.3, fig. 7.5 (right)",
            statement="c = tau(t0), k < 4/(f c^2) (printed 4/(t c^2)): complex eigenvalues, "
            "oscillations",
            trajectories=runs[1],
            expect_oscillation=True,
        ),
    ]


# --- Studies: chapter 8 -------------------------------------------------------------------------


def _fig8_6(out_dir: Path, *, fast: bool) -> list[Claim]:
    theta0 = math.radians(72.0)
    region = turn_start_region(
        TURN, theta0_rad=theta0, nx=24 if fast else 60, ny=36 if fast else 100,
        grid=120 if fast else 300, y_span_m=_TURN_Y_SPAN_M,
    )  # fmt: skip
    half = TURN.width_m / 2.0
    fig = _new_figure(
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
    _save_figure(fig, out_dir / "fig8.6.png")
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
            _verdict(timing_ok),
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
            _verdict(bool(region.feasible.any()) and mismatches == 0),
        ),
    ]


# --- Studies: appendix A ------------------------------------------------------------------------

_MODELS = (
    WrongMatchModel(order=1),
    WrongMatchModel(order=2),
    WrongMatchModel(order=3),
    WrongMatchModel(order=1, n_low=30.0),
)
_SIGMA0_S = 0.5
_EPS_MAX = 0.1


def _acceptable_range(n: np.ndarray, eps: np.ndarray) -> tuple[float, float]:
    ok = n[eps <= _EPS_MAX]
    return (float(ok.min()), float(ok.max())) if ok.size else (math.nan, math.nan)


def _figA_4(out_dir: Path, *, fast: bool) -> list[Claim]:  # noqa: N802  (thesis figure id)
    n = np.linspace(0.0, 100.0, 201 if fast else 1001)
    fig = _new_figure(
        1,
        title="Thesis fig. A.4: probability xi(N) of a wrong match (smooth-steps)",
        caption="Perlin smooth-steps S_n((N - N_low)/(N_max - N_low)), N_max = 100.",
        width_in=6.5,
    )
    ax = fig.subplots(1, 1)
    ok = True
    for model in _MODELS:
        xi = model.probability(n)
        ok = ok and bool(np.all((xi >= 0.0) & (xi <= 1.0)) and np.all(np.diff(xi) >= -1e-15))
        ax.plot(n, xi, label=model.label())
    ax.set_xlabel("N, features in a wall strip")
    ax.set_ylabel("xi(N), wrong-match probability")
    ax.grid(visible=True, alpha=0.3)
    ax.legend()
    _save_figure(fig, out_dir / "figA.4.png")
    return [
        Claim(
            "figA.4-probability",
            "app. A, fig. A.4",
            "0 <= xi(N) <= 1 for every N, growing with the number of features up to N_max = 100",
            f"{len(_MODELS)} smooth-steps sampled at {n.size} N: in [0, 1] and non-decreasing: "
            f"{ok}",
            _verdict(ok),
        )
    ]


def _figA_5(out_dir: Path, *, fast: bool) -> list[Claim]:  # noqa: N802  (thesis figure id)
    n = np.linspace(0.5, 99.5, 400 if fast else 4000)
    gains = (0.5, 1.0, 2.0)
    model = _MODELS[0]
    fig = _new_figure(
        2,
        title="Thesis fig. A.5: worst-case control error eps(N) for different k",
        caption=(
            f"Printed form eps = 6 k sigma0^2 / N_eff (Tau Balancing), 3 k sigma0^2 / N_eff "
            f"(Single Wall), N_eff = N(1 - xi(N)), xi = {model.label()}. Chosen: sigma0 = "
            f"{_SIGMA0_S} s; dotted line: acceptable error {_EPS_MAX} rad/s; dashed: corrected "
            "form 6 k sigma0 / sqrt(N_eff) for k = 1 (erratum E9)."
        ),
    )
    axes = fig.subplots(1, 2)
    widths: dict[ControlLaw, list[float]] = {}
    increasing = True
    for ax, law in zip(axes, ControlLaw, strict=True):
        previous = None
        widths[law] = []
        for k in gains:
            eps = control_error(n, gain=k, sigma0_s=_SIGMA0_S, law=law, model=model)
            low, high = _acceptable_range(n, eps)
            widths[law].append(high - low if math.isfinite(low) else 0.0)
            if previous is not None:
                increasing = increasing and bool(np.all(eps > previous))
            previous = eps
            ax.semilogy(n, eps, label=f"k = {k:g}")
        corrected = control_error(
            n, gain=1.0, sigma0_s=_SIGMA0_S, law=law, model=model,
            worst_case=WorstCase.STANDARD_DEVIATION,
        )  # fmt: skip
        ax.semilogy(n, corrected, "k--", linewidth=0.9, label="k = 1, corrected (sigma)")
        ax.axhline(_EPS_MAX, color="grey", linestyle=":")
        ax.axvline(optimal_feature_count(model), color="grey", linewidth=0.8)
        ax.set_title("Tau Balancing" if law is ControlLaw.TAU_BALANCING else "Single Wall")
        ax.set_xlabel("N, features in a wall strip")
        ax.set_ylabel("eps(N) [rad/s]")
        ax.grid(visible=True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    _save_figure(fig, out_dir / "figA.5.png")

    claims = []
    tightens = all(all(a > b for a, b in itertools.pairwise(w)) for w in widths.values())
    claims.append(
        Claim(
            "figA.5-gain",
            "app. A, fig. A.5",
            "the control error increases with k while the range of N with acceptable error "
            "tightens",
            f"eps increases with k at every N: {increasing}; widths of the range with eps <= "
            f"{_EPS_MAX} rad/s for k = {gains}: "
            + "; ".join(f"{law.value} {[round(w, 1) for w in ws]}" for law, ws in widths.items()),
            _verdict(increasing and tightens),
        )
    )
    fine = np.linspace(0.01, 99.99, 200001)
    rows = []
    worst = 0.0
    for m in _MODELS:
        root = optimal_feature_count(m)
        eps = control_error(
            fine, gain=1.0, sigma0_s=_SIGMA0_S, law=ControlLaw.TAU_BALANCING, model=m
        )
        argmin = float(fine[int(np.argmin(eps))])
        worst = max(worst, abs(root - argmin))
        rows.append(f"{m.label()}: root {root:.3f}, argmin {argmin:.3f}")
    claims.append(
        Claim(
            "figA.5-optimum",
            "app. A, d eps/dN = 0",
            "the error is minimised where xi(N) + N xi'(N) - 1 = 0",
            "; ".join(rows) + f"; largest |root - argmin| = {worst:.1e} (grid step 5e-4)",
            _verdict(worst < 2e-3),
        )
    )
    rng = np.random.default_rng(5)
    counts = np.array([4, 8, 16, 32, 64])
    trials = 4000 if fast else 20000
    quantiles = np.array([
        float(np.quantile(monte_carlo_control_error(
            rng, n_effective=int(c), gain=1.0, sigma0_s=_SIGMA0_S, law=ControlLaw.TAU_BALANCING,
            trials=trials,
        ), 0.9973))
        for c in counts
    ])  # fmt: skip
    slope = float(np.polyfit(np.log(counts), np.log(quantiles), 1)[0])
    bound = 6.0 * _SIGMA0_S / np.sqrt(counts)
    claims.append(
        Claim(
            "figA.5-worst-case",
            "app. A, eps_Tb and eps_Sw",
            "worst case +-3 sigma^2(N): eps_Tb = 6 k sigma0^2 / N, i.e. eps falls as 1/N",
            f"Monte Carlo ({trials} trials per N, k = 1, sigma0 = {_SIGMA0_S} s) 99.73% quantile "
            f"of |u* - u| at N = {counts.tolist()}: {np.round(quantiles, 4).tolist()}; log-log "
            f"slope {slope:.3f} (printed form predicts -1)",
            _verdict(abs(slope + 1.0) < 0.1),
            corrected=(
                f"+-3 sigma (a standard deviation): eps_Tb = 6 k sigma0 / sqrt(N), slope -0.5; "
                f"measured {slope:.3f}; quantiles below that bound: "
                f"{bool(np.all(quantiles <= bound))}"
            ),
            corrected_verdict=_verdict(
                abs(slope + 0.5) < 0.05 and bool(np.all(quantiles <= bound))
            ),
            erratum="E9",
        )
    )
    return claims


def _figA_6(out_dir: Path, *, fast: bool) -> list[Claim]:  # noqa: N802  (thesis figure id)
    n = np.linspace(0.5, 99.5, 400 if fast else 4000)
    fig = _new_figure(
        1,
        title="Thesis fig. A.6: eps(N) for different xi(N)",
        caption=(
            f"Tau Balancing, printed form 6 k sigma0^2 / N_eff, k = 1, sigma0 = {_SIGMA0_S} s "
            f"(chosen); dotted: acceptable error {_EPS_MAX} rad/s; ticks: optimum N*."
        ),
        width_in=6.5,
    )
    ax = fig.subplots(1, 1)
    curves = []
    ranges = []
    for model in _MODELS:
        eps = control_error(
            n, gain=1.0, sigma0_s=_SIGMA0_S, law=ControlLaw.TAU_BALANCING, model=model
        )
        curves.append(eps)
        ranges.append(_acceptable_range(n, eps))
        (line,) = ax.semilogy(n, eps, label=model.label())
        ax.axvline(optimal_feature_count(model), color=line.get_color(), linewidth=0.6)
    ax.axhline(_EPS_MAX, color="grey", linestyle=":")
    ax.set_xlabel("N, features in a wall strip")
    ax.set_ylabel("eps(N) [rad/s]")
    ax.grid(visible=True, which="both", alpha=0.3)
    ax.legend()
    _save_figure(fig, out_dir / "figA.6.png")
    small = n <= 5.0
    stack = np.array(curves)[:, small]
    spread = float(np.max((stack.max(axis=0) - stack.min(axis=0)) / stack.min(axis=0)))
    distinct = len({(round(a, 1), round(b, 1)) for a, b in ranges}) > 1
    return [
        Claim(
            "figA.6-small-n",
            "app. A, fig. A.6",
            "the control error is the same for different xi(N) when N is small, while the "
            "range of N with acceptable error changes",
            f"largest relative spread between the {len(_MODELS)} curves for N <= 5: "
            f"{spread:.2%}; acceptable ranges {[(round(a, 1), round(b, 1)) for a, b in ranges]}",
            _verdict(spread < 0.02 and distinct),
        )
    ]


# --- Study: claims without figures --------------------------------------------------------------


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
            _verdict(cf.worst() < 1e-9),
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
            _verdict(ok_rest),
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
                _verdict(lin.matrix_printed < 1e-6 and lin.matrix_derived < 1e-6),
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
            _verdict(printed_ok),
            corrected=""
            if printed_ok
            else f"derived eigenvalues (trace/determinant of the printed matrix): max abs diff "
            f"{lin.eigen_derived:.1e}",
            corrected_verdict=None if printed_ok else _verdict(lin.eigen_derived < 1e-6),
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
                    _verdict(printed_ok),
                    corrected=(
                        "derived (1+R)^2 (k_f f_f^2 + k_m f_m^2)^2 > 2 v^2 (k_f f_f + k_m f_m): "
                        f"{lin.condition_mismatches_derived} mismatches; {sim_text}"
                    ),
                    corrected_verdict=_verdict(derived_ok),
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
                    _verdict(printed_ok and derived_ok),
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
            _verdict(stable),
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
            corrected_verdict=_verdict(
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
            _verdict(worst < 1e-6),
        ),
        Claim(
            "hold-map-numerator",
            "ch. 7.4",
            "the numerator of g' is positive for x < R and -pi/4 < phi < 3pi/4",
            f"minimum of 1 + (R - x)(cos phi + sin phi) on that set (R = 2, grid): "
            f"{numerator_min:.3g}",
            _verdict(numerator_min > 0.0),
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
            corrected_verdict=_verdict(inside < 1.0 < outside),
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
            _verdict(
                traj.exit_reason is ExitReason.COMPLETED and final_x < 1e-3 and final_t < 1e-3
            ),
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
            _verdict(rel < 2e-3 and abs(derived - formula) < 1e-12),
        )
    ]


# --- Registry, running, report ------------------------------------------------------------------


def default_registry() -> Registry:
    """The built-in studies: the Eulerian ones in thesis order, then the Lagrangian ones.

    The Lagrangian studies (figs. 3.4-3.6, ``ttt-alpha-beta``, ``figA.meas``) come from
    :func:`taunav.experiments.lagrangian.lagrangian_studies`; each call makes a fresh registry.
    """
    from taunav.experiments.lagrangian import lagrangian_studies  # noqa: PLC0415  (imports us)

    return Registry(
        (
            Study("claims", "Claims of ch. 6-8 without figures", _claims),
            Study("fig6.4", "Thesis fig. 6.4: Tau Balancing (6.1), k below the bound",
                  _fig6_4, ("fig6.4.png",)),
            Study("fig6.5", "Thesis fig. 6.5: Tau Balancing (6.1), k above the bound",
                  _fig6_5, ("fig6.5.png",)),
            Study("fig6.6", "Thesis fig. 6.6: (6.1) with k = 0.14 vs (6.4) with 0.12",
                  _fig6_6, ("fig6.6.png",)),
            Study("fig7.4", "Thesis fig. 7.4: Single Wall, c = 1.8, both sides of the bound",
                  _fig7_4, ("fig7.4.png",)),
            Study("fig7.5", "Thesis fig. 7.5: Single Wall, c = tau(t0)", _fig7_5, ("fig7.5.png",)),
            Study("fig8.6", "Thesis fig. 8.6: start region of a 90 deg turn, theta0 = 72 deg",
                  _fig8_6, ("fig8.6.png",)),
            Study("figA.4", "Thesis fig. A.4: wrong-match probability xi(N)",
                  _figA_4, ("figA.4.png",)),
            Study("figA.5", "Thesis fig. A.5: control error eps(N) for different k",
                  _figA_5, ("figA.5.png",)),
            Study("figA.6", "Thesis fig. A.6: eps(N) for different xi(N)",
                  _figA_6, ("figA.6.png",)),
            *lagrangian_studies(),
        )
    )  # fmt: skip


def run_studies(
    studies: Sequence[Study], *, out_dir: Path, fast: bool = False
) -> list[StudyResult]:
    """Run studies in order, each writing into ``out_dir``.

    Returns:
        One result per study.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    results = []
    for study in studies:
        claims = tuple(study.run(out_dir, fast=fast))
        files = tuple(out_dir / name for name in study.figures if (out_dir / name).exists())
        results.append(StudyResult(study=study, claims=claims, files=files))
    return results


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_report(results: Sequence[StudyResult], *, fast: bool) -> str:
    """REPORT.md as a string: a summary, then one table of claims per study."""
    claims = [c for r in results for c in r.claims]
    printed_agree = sum(c.verdict is Verdict.AGREE for c in claims)
    final_agree = sum(c.final_verdict is Verdict.AGREE for c in claims)
    lines = [
        "# taunav reproduce: the thesis's figures and claims",
        "",
        (
            f"Mode: {'fast (fewer samples, coarser grids)' if fast else 'full'}. "
            'Thesis: "Dictionary of motion primitives for vision-based navigation using Optical '
            "Flow\" (master's thesis, Politecnico di Torino / Boston University); errata: "
            "`ERRATA.md`."
        ),
        "",
        (
            f"Chosen where the thesis prints no value: {_PARAMS_TEXT}; corridor half-width "
            f"R = {R_CORRIDOR_M:g} m (ch. 6), wall at R = {R_WALL_M:g} m (ch. 7), L turn of "
            f"width {TURN.width_m:g} m (ch. 8). Figure captions repeat them."
        ),
        "",
        "## Summary",
        "",
        (
            f"- {len(claims)} claims checked; {printed_agree} agree as printed, "
            f"{len(claims) - printed_agree} disagree as printed."
        ),
        f"- After errata: {final_agree} agree, {len(claims) - final_agree} disagree.",
    ]
    disagreements = [c for c in claims if c.verdict is Verdict.DISAGREE]
    if disagreements:
        lines.append("- Disagreements as printed: " + ", ".join(
            f"`{c.claim_id}`" + (f" ({c.erratum})" if c.erratum else "") for c in disagreements
        ) + ".")  # fmt: skip
    for result in results:
        lines += ["", f"## {result.study.study_id}: {result.study.title}", ""]
        for path in result.files:
            lines += [f"![{path.stem}]({path.name})", ""]
        if not result.claims:
            lines.append("No claims.")
            continue
        lines += [
            "| claim | thesis (source) | thesis states | measured | verdict | after errata |",
            "|---|---|---|---|---|---|",
        ]
        for c in result.claims:
            after = (
                f"{c.corrected} -> **{c.corrected_verdict.value}**"
                if c.corrected_verdict is not None
                else "-"
            )
            if c.erratum:
                after += f" ({c.erratum})"
            lines.append(
                f"| `{c.claim_id}` | {_cell(c.source)} | {_cell(c.statement)} | "
                f"{_cell(c.measured)} | **{c.verdict.value}** | {_cell(after)} |"
            )
    return "\n".join(lines) + "\n"


def write_report(results: Sequence[StudyResult], *, out_dir: Path, fast: bool) -> Path:
    """Write REPORT.md atomically into ``out_dir``; return its path."""
    path = out_dir / "REPORT.md"
    _write_atomic(path, render_report(results, fast=fast).encode("utf-8"))
    return path


def reproduce(
    selection: Sequence[str],
    *,
    out_dir: Path,
    fast: bool = False,
    registry: Registry | None = None,
) -> list[StudyResult]:
    """Run the selected studies (``all`` or ids) and write their figures and REPORT.md.

    Raises:
        ConfigError: For an unknown id (listing the valid ones).
    """
    chosen = (registry or default_registry()).resolve(selection)
    results = run_studies(chosen, out_dir=out_dir, fast=fast)
    write_report(results, out_dir=out_dir, fast=fast)
    return results
