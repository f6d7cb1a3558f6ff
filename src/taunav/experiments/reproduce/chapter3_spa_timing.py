"""Chapter 3.2.1, the timing of the Sense-Perceive-Act cycle: the ``ttt-alpha-beta`` sweep.

The turning paths of the TTT study are driven with the cycle for a grid of sense (alpha) and act
(beta) durations, with tracks of at most 3 s to stay within about a minute; "best near
alpha / beta = 1.5" is tested as "the sense-phase errors with alpha / beta in [1, 2.25] are lower
than the others" (one-sided Mann-Whitney U).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

import numpy as np

from taunav.experiments.reproduce.figures import (
    LAGRANGIAN_HEIGHT_IN,
    LAGRANGIAN_WIDTH_IN,
    new_figure,
    save_figure,
)
from taunav.experiments.reproduce.lagrangian.common import FloatArray, median, pct
from taunav.experiments.reproduce.lagrangian.pooling import (
    held_errors,
    pool_sense_phases,
    relative_error,
)
from taunav.experiments.reproduce.lagrangian.ttt import (
    THESIS_ALPHA_S,
    THESIS_BETA_S,
    THESIS_RATIO,
    TURNING,
    SpaTiming,
)
from taunav.experiments.reproduce.registry import Claim, Study, verdict

if TYPE_CHECKING:
    from pathlib import Path

    from taunav.experiments.reproduce.lagrangian.session import Session

__all__ = ["studies"]

#: ttt-alpha-beta grid (thesis 3.2.1 ranges: alpha 0.1-0.8 s, beta 0.1-0.5 s).
_GRID_ALPHA_S: Final = (0.1, 0.2, 0.4, 0.6, 0.8)
_GRID_BETA_S: Final = (0.1, 0.25, 0.5)
_GRID_ALPHA_FAST_S: Final = (0.2, 0.4)
_GRID_BETA_FAST_S: Final = (0.25,)
_GRID_DURATION_S: Final = 3.0
#: "Best near 1.5" is read as: errors with alpha/beta in the band are lower than outside it.
_SIGNIFICANCE: Final = 0.05
_RATIO_FACTOR: Final = 1.5  # "close to 1.5": within a factor 1.5 (1.0 - 2.25)


@dataclass(frozen=True)
class _LowerTest:
    p_value: float
    text: str


def _lower_test(inside: list[FloatArray], outside: list[FloatArray]) -> _LowerTest:
    """One-sided Mann-Whitney U: are the errors ``inside`` lower than ``outside``?"""
    from scipy import stats  # noqa: PLC0415  (only this study needs it)

    a = np.concatenate(inside) if inside else np.empty(0)
    b = np.concatenate(outside) if outside else np.empty(0)
    if a.size < 3 or b.size < 3:
        return _LowerTest(math.nan, f"too few sense phases to compare ({a.size} vs {b.size})")
    p_value = float(stats.mannwhitneyu(a, b, alternative="less").pvalue)
    return _LowerTest(
        p_value,
        f"median {pct(median(a))} ({a.size} phases) vs {pct(median(b))} ({b.size} phases), "
        f"one-sided p = {p_value:.3g}",
    )


def _argmin_cell(values: FloatArray) -> tuple[int, int]:
    """Row and column of the smallest finite value (NaN cells never win; (0, 0) if none)."""
    filled = np.where(np.isfinite(values), values, np.inf)
    row, column = np.unravel_index(int(np.argmin(filled)), values.shape)
    return int(row), int(column)


def _ttt_alpha_beta(session: Session, out_dir: Path, *, fast: bool) -> list[Claim]:
    base = session.ttt_config(fast=fast)
    # Tracks of at most 3 s keep the 15-cell sweep to about a minute; in fast mode this is
    # the base configuration, so the (0.4, 0.25) cell is fig. 3.6's run.
    cfg = dataclasses.replace(base, duration_s=min(base.duration_s, _GRID_DURATION_S))
    alphas = _GRID_ALPHA_FAST_S if fast else _GRID_ALPHA_S
    betas = _GRID_BETA_FAST_S if fast else _GRID_BETA_S
    window_err = np.full((len(alphas), len(betas)), math.nan)
    held_err = np.full_like(window_err, math.nan)
    cell_errors: dict[tuple[int, int], FloatArray] = {}
    for i, alpha in enumerate(alphas):
        for j, beta in enumerate(betas):
            spa = SpaTiming(alpha_s=alpha, beta_s=beta)
            errors, held = [], []
            for path in TURNING:
                run = session.run(path, spa, fast=fast, config=cfg)
                pooled = pool_sense_phases(run, trim_fraction=cfg.trim_fraction)
                errors.append(relative_error(pooled.perceived_tau_s, pooled.geometric_tau_s))
                held.append(held_errors(run, pooled))
            cell_errors[i, j] = np.concatenate(errors)
            window_err[i, j] = median(cell_errors[i, j])
            held_err[i, j] = median(np.concatenate(held))
    ratios = np.asarray([[a / b for b in betas] for a in alphas])
    best = _argmin_cell(window_err)
    best_held = _argmin_cell(held_err)
    best_ratio = float(ratios[best])
    best_held_ratio = float(ratios[best_held])
    thesis = (alphas.index(THESIS_ALPHA_S), betas.index(THESIS_BETA_S))
    rank = int(np.sum(window_err < window_err[thesis])) + 1
    per_ratio: dict[float, float] = {}
    for ratio, err in zip(ratios.ravel(), window_err.ravel(), strict=True):
        key = round(float(ratio), 3)
        per_ratio[key] = min(per_ratio.get(key, math.inf), float(err))
    continuous = [session.run(p, None, fast=fast, config=cfg) for p in TURNING]
    no_spa = median(
        np.concatenate([relative_error(r.perceived_tau_s, r.geometric_tau_s) for r in continuous])
    )

    _draw_grid(
        out_dir / "ttt-alpha-beta.png",
        alphas=alphas,
        betas=betas,
        window_err=window_err,
        held_err=held_err,
        ratios=ratios,
        no_spa=no_spa,
        caption=session.caption(fast=fast) + f" Tracks of at most {cfg.duration_s:g} s. "
        "Error: median over the right and left paths of |pooled perceived - mean "
        "geometric| / geometric per sense phase; 'held': the latest pooled value vs the "
        "geometric tau at every frame.",
    )

    low, high = THESIS_RATIO / _RATIO_FACTOR, THESIS_RATIO * _RATIO_FACTOR
    band = [low <= ratios[cell] <= high for cell in cell_errors]
    inside = [e for e, b in zip(cell_errors.values(), band, strict=True) if b]
    outside = [e for e, b in zip(cell_errors.values(), band, strict=True) if not b]
    test = _lower_test(inside, outside)
    listing = ", ".join(f"{r:g}: {pct(e)}" for r, e in sorted(per_ratio.items()))
    return [
        Claim(
            "ttt-alpha-beta-best",
            "ch. 3.2.1",
            "the best results are obtained when alpha/beta is close to 1.5 (alpha = 0.4 s, "
            "beta = 0.25 s, v = 0.5 m/s)",
            f"grid alpha {list(alphas)} s x beta {list(betas)} s on the turning paths: "
            f"lowest median error {pct(float(window_err[best]))} at alpha = "
            f"{alphas[best[0]]:g} s, beta = {betas[best[1]]:g} s (ratio {best_ratio:.3g}); "
            f"thesis's (0.4, 0.25) gives {pct(float(window_err[thesis]))} (rank {rank} of "
            f"{window_err.size}); best error per ratio: {listing}; no SPA "
            f"{pct(no_spa)}. Held-value error is lowest at ratio {best_held_ratio:.3g} "
            f"(alpha = {alphas[best_held[0]]:g} s, beta = {betas[best_held[1]]:g} s, "
            f"{pct(float(held_err[best_held]))}). Sense phases with ratio in [{low:g}, "
            f"{high:g}] vs outside: {test.text}. Agree if the errors in that band are lower "
            f"than outside it (one-sided Mann-Whitney U, p < {_SIGNIFICANCE:g}); tracks of at "
            f"most {cfg.duration_s:g} s",
            verdict(test.p_value < _SIGNIFICANCE),
        )
    ]


def _draw_grid(
    path: Path,
    *,
    alphas: tuple[float, ...],
    betas: tuple[float, ...],
    window_err: FloatArray,
    held_err: FloatArray,
    ratios: FloatArray,
    no_spa: float,
    caption: str,
) -> None:
    fig = new_figure(
        2,
        title="Sense-Perceive-Act timing: error per alpha and beta (turning paths)",
        caption=caption,
        width_in=LAGRANGIAN_WIDTH_IN,
        height_in=LAGRANGIAN_HEIGHT_IN,
    )
    heat, scatter = fig.subplots(1, 2)
    image = heat.imshow(100 * window_err, origin="lower", cmap="viridis", aspect="auto")
    heat.set_xticks(range(len(betas)), [f"{b:g}" for b in betas])
    heat.set_yticks(range(len(alphas)), [f"{a:g}" for a in alphas])
    heat.set_xlabel("beta (act) [s]")
    heat.set_ylabel("alpha (sense) [s]")
    for i in range(len(alphas)):
        for j in range(len(betas)):
            heat.text(
                j,
                i,
                f"{100 * window_err[i, j]:.1f}",
                ha="center",
                va="center",
                fontsize=8,
                color="white",
            )
    fig.colorbar(image, ax=heat, label="median relative error [%]")
    order = np.argsort(ratios.ravel())
    scatter.plot(
        ratios.ravel()[order],
        100 * window_err.ravel()[order],
        "o",
        label="pooled vs geometric (sense phase)",
    )
    scatter.plot(
        ratios.ravel()[order],
        100 * held_err.ravel()[order],
        "s",
        alpha=0.7,
        label="held value vs geometric (every frame)",
    )
    scatter.axhline(100 * no_spa, color="grey", linestyle=":", label="no SPA, per frame")
    scatter.axvline(THESIS_RATIO, color="red", linestyle="--", label="thesis: alpha/beta ~ 1.5")
    scatter.set_xscale("log")
    ticks = sorted({round(float(r), 3) for r in ratios.ravel()} | {THESIS_RATIO})
    scatter.set_xticks(ticks, [f"{t:g}" for t in ticks], fontsize=7)
    scatter.minorticks_off()
    scatter.set_xlabel("alpha / beta")
    scatter.set_ylabel("median relative error [%]")
    scatter.grid(visible=True, alpha=0.3)
    scatter.legend(fontsize=7)
    save_figure(fig, path, tight=False)


def studies(session: Session) -> tuple[Study, ...]:
    """The ``ttt-alpha-beta`` study, sharing the simulations of ``session``."""
    return (
        Study(
            "ttt-alpha-beta",
            "Thesis 3.2.1: error per alpha/beta ratio of the SPA cycle",
            functools.partial(_ttt_alpha_beta, session),
            ("ttt-alpha-beta.png",),
        ),
    )
