"""Chapter 3.2.1, the TTT study: figs. 3.4-3.6, geometric against perceived time-to-transit.

Figs. 3.4 and 3.5 compare, on the straight, right and left paths without the Sense-Perceive-Act
cycle, the geometric tau of one feature with the tau the pipeline perceives per frame; fig. 3.6
does the same with the cycle (Algorithm 1, alpha = 0.4 s, beta = 0.25 s), pooling each sense
phase (:mod:`taunav.experiments.reproduce.lagrangian`).
"""

from __future__ import annotations

import functools
import math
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
    pool_sense_phases,
    pool_windows,
    relative_error,
)
from taunav.experiments.reproduce.lagrangian.ttt import PATHS, TURNING, SpaTiming, TttPath
from taunav.experiments.reproduce.registry import Claim, Study, verdict

if TYPE_CHECKING:
    from pathlib import Path

    from taunav.experiments.reproduce.lagrangian.session import Session

__all__ = ["studies"]

_COLOURS: Final = {
    TttPath.STRAIGHT: "tab:blue",
    TttPath.RIGHT: "tab:orange",
    TttPath.LEFT: "tab:green",
}
#: Verdict thresholds, stated in the claims.
_SIMILAR_MAX: Final = 0.10  # "quite similar": median error below 10 %
_DIFFERS_MIN: Final = 0.25  # "differs a lot": median error of at least 25 %
_GREAT_MIN: Final = 0.5  # "a great improvement": at least halves the error


def _smooth(t_s: FloatArray, values: FloatArray, *, window: int) -> tuple[FloatArray, FloatArray]:
    """Moving median of the finite samples (the thesis's 'interpolation functions')."""
    ok = np.isfinite(values)
    t, v = t_s[ok], values[ok]
    if v.size < window:
        return t, v
    windows = np.lib.stride_tricks.sliding_window_view(v, window)
    half = window // 2
    return t[half : half + windows.shape[0]], np.median(windows, axis=1)


def _correlation(a: FloatArray, b: FloatArray) -> float:
    """Pearson correlation over the pairs where both are finite; NaN if undefined."""
    ok = np.isfinite(a) & np.isfinite(b)
    if np.count_nonzero(ok) < 3 or np.std(a[ok]) == 0.0 or np.std(b[ok]) == 0.0:
        return math.nan
    return float(np.asarray(np.corrcoef(a[ok], b[ok]))[0, 1])


def _fig3_4(session: Session, out_dir: Path, *, fast: bool) -> list[Claim]:
    runs = session.continuous(fast=fast)
    window = 15 if not fast else 9
    fig = new_figure(
        2,
        title="Thesis fig. 3.4: geometric (left) and perceived (right) TTT, no Sense-Perceive-Act",
        caption=session.caption(fast=fast),
        width_in=LAGRANGIAN_WIDTH_IN,
        height_in=LAGRANGIAN_HEIGHT_IN,
    )
    left, right = fig.subplots(1, 2, sharey=True)
    for path, run in runs.items():
        colour = _COLOURS[path]
        left.plot(run.t_s, run.geometric_tau_s, color=colour, label=path.value)
        right.plot(run.t_s, run.perceived_tau_s, ".", color=colour, markersize=2, alpha=0.35)
        t, smooth = _smooth(run.t_s, run.perceived_tau_s, window=window)
        right.plot(t, smooth, color=colour, label=f"{path.value} (moving median)")
    for ax, name in ((left, "geometric"), (right, "perceived")):
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{name} tau [s]")
        ax.grid(visible=True, alpha=0.3)
        ax.legend(fontsize=7)
    save_figure(fig, out_dir / "fig3.4.png", tight=False)

    errors = {p: relative_error(r.perceived_tau_s, r.geometric_tau_s) for p, r in runs.items()}
    med = {p: median(e) for p, e in errors.items()}
    straight, turn_right = runs[TttPath.STRAIGHT], runs[TttPath.RIGHT]
    span = min(float(straight.t_s[-1]), float(turn_right.t_s[-1]))
    slopes = {}
    for path, run in ((TttPath.STRAIGHT, straight), (TttPath.RIGHT, turn_right)):
        inside = run.t_s <= span
        slopes[path] = float(np.polyfit(run.t_s[inside], run.geometric_tau_s[inside], 1)[0])
    corr = {
        path: _correlation(run.perceived_tau_s, run.geometric_tau_s) for path, run in runs.items()
    }
    tracked = {p: float(np.mean(np.isfinite(r.perceived_tau_s))) for p, r in runs.items()}
    per_path = "; ".join(
        f"{p.value}: {pct(med[p])} over {r.size} frames ({r.t_s[-1]:.2f} s, feature tracked "
        f"in {100 * tracked[p]:.0f}%), correlation with geometric {corr[p]:.2f}"
        for p, r in runs.items()
    )
    return [
        Claim(
            "ttt-straight-similar",
            "ch. 3.2.1, fig. 3.4",
            "when moving forward, geometric and perceived TTT are quite similar",
            f"straight path: median relative error {pct(med[TttPath.STRAIGHT])} per frame "
            f"(agree if below {_SIMILAR_MAX:.0%})",
            verdict(med[TttPath.STRAIGHT] < _SIMILAR_MAX),
        ),
        Claim(
            "ttt-right-geometric-faster",
            "ch. 3.2.1, fig. 3.4",
            "when turning away from the feature (rightward), geometric TTT decreases faster "
            "than when moving forward",
            f"least-squares slope of geometric tau over the first {span:.2f} s: straight "
            f"{slopes[TttPath.STRAIGHT]:.3f} s/s, right {slopes[TttPath.RIGHT]:.3f} s/s",
            verdict(slopes[TttPath.RIGHT] < slopes[TttPath.STRAIGHT]),
        ),
        Claim(
            "ttt-right-differs",
            "ch. 3.2.1, fig. 3.4",
            "when turning rightward, perceived TTT is very noisy and differs a lot from the "
            "geometric one",
            f"right path: median relative error {pct(med[TttPath.RIGHT])} per frame (agree "
            f"if at least {_DIFFERS_MIN:.0%}); per path: {per_path}",
            verdict(med[TttPath.RIGHT] >= _DIFFERS_MIN),
        ),
        Claim(
            "ttt-left-worse",
            "ch. 3.2.1, fig. 3.4",
            "turning towards the feature (leftward) is even worse than turning away: the two "
            "curves have nothing in common",
            f"median relative error left {pct(med[TttPath.LEFT])} vs right "
            f"{pct(med[TttPath.RIGHT])}; correlation of perceived with geometric tau: left "
            f"{corr[TttPath.LEFT]:.2f}, right {corr[TttPath.RIGHT]:.2f}, straight "
            f"{corr[TttPath.STRAIGHT]:.2f} (agree if the left error is the larger). The "
            "pipeline measures |tau| (thesis 5.2); turning left, the rotational flow opposes "
            "the expansion of a feature on the left, and the magnitude of the sum is what "
            "|tau| sees",
            verdict(med[TttPath.LEFT] > med[TttPath.RIGHT]),
        ),
    ]


def _fig3_5(session: Session, out_dir: Path, *, fast: bool) -> list[Claim]:
    runs = session.continuous(fast=fast)
    window = 15 if not fast else 9
    fig = new_figure(
        3,
        title="Thesis fig. 3.5: geometric vs perceived TTT, no Sense-Perceive-Act",
        caption=session.caption(fast=fast),
        width_in=4.2,
        height_in=LAGRANGIAN_HEIGHT_IN,
    )
    axes = fig.subplots(1, 3, sharey=True)
    med = {}
    for ax, (path, run) in zip(axes, runs.items(), strict=True):
        med[path] = median(relative_error(run.perceived_tau_s, run.geometric_tau_s))
        ax.plot(run.t_s, run.geometric_tau_s, color="black", label="geometric (eq. 3.2)")
        ax.plot(
            run.t_s,
            run.perceived_tau_s,
            ".",
            color=_COLOURS[path],
            markersize=2,
            alpha=0.4,
            label="perceived, per frame",
        )
        t, smooth = _smooth(run.t_s, run.perceived_tau_s, window=window)
        ax.plot(t, smooth, color=_COLOURS[path], label="perceived, moving median")
        ax.set_title(f"{path.value}: median error {pct(med[path])}", fontsize=10)
        ax.set_xlabel("t [s]")
        ax.grid(visible=True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("tau [s]")
    save_figure(fig, out_dir / "fig3.5.png", tight=False)
    straight = med[TttPath.STRAIGHT]
    worst = min(med[p] for p in TURNING)
    return [
        Claim(
            "ttt-no-spa-turning",
            "ch. 3.2.1, fig. 3.5",
            "without Algorithm 1, perceived TTT is no proxy for the geometric one on the "
            "turning paths (a dictionary of motion primitives cannot be built on it)",
            f"median relative error per frame: straight {pct(straight)}, right "
            f"{pct(med[TttPath.RIGHT])}, left {pct(med[TttPath.LEFT])} (agree if both "
            f"turning paths reach {_DIFFERS_MIN:.0%})",
            verdict(worst >= _DIFFERS_MIN),
        )
    ]


def _fig3_6(session: Session, out_dir: Path, *, fast: bool) -> list[Claim]:
    spa = SpaTiming()
    cfg = session.ttt_config(fast=fast)
    n_sense, n_act = spa.frames(cfg.camera.rate_hz)
    continuous = session.continuous(fast=fast)
    runs = {path: session.run(path, spa, fast=fast) for path in PATHS}
    fig = new_figure(
        3,
        title=f"Thesis fig. 3.6: geometric vs perceived TTT with "
        f"Sense-Perceive-Act (alpha = {spa.alpha_s:g} s, beta = {spa.beta_s:g} s)",
        caption=session.caption(fast=fast) + " Perceived: trimmed mean of each "
        "sense phase (Algorithm 1), drawn over the phase; grey: act phases.",
        width_in=4.2,
        height_in=LAGRANGIAN_HEIGHT_IN,
    )
    axes = fig.subplots(1, 3, sharey=True)
    before: list[FloatArray] = []
    after: list[FloatArray] = []
    pooled_only: list[FloatArray] = []
    lines = []
    for ax, path in zip(axes, PATHS, strict=True):
        run, plain = runs[path], continuous[path]
        pooled = pool_sense_phases(run, trim_fraction=cfg.trim_fraction)
        err_spa = relative_error(pooled.perceived_tau_s, pooled.geometric_tau_s)
        err_plain = relative_error(plain.perceived_tau_s, plain.geometric_tau_s)
        windows = pool_windows(plain, window_fields=n_sense, trim_fraction=cfg.trim_fraction)
        err_windows = relative_error(windows.perceived_tau_s, windows.geometric_tau_s)
        before.append(err_plain)
        after.append(err_spa)
        pooled_only.append(err_windows)
        lines.append(
            f"{path.value}: {pct(median(err_plain))} -> {pct(median(err_spa))} "
            f"({pooled.size} sense phases; no-SPA pooled over {n_sense}-frame windows: "
            f"{pct(median(err_windows))})"
        )
        acting = run.sense_index < 0
        ax.fill_between(
            run.t_s,
            0,
            1,
            where=acting,
            color="0.85",
            step="pre",
            transform=ax.get_xaxis_transform(),
            linewidth=0,
        )
        ax.plot(run.t_s, run.geometric_tau_s, color="black", label="geometric (eq. 3.2)")
        sensed = ~acting
        ax.plot(
            run.t_s[sensed],
            run.perceived_tau_s[sensed],
            ".",
            color=_COLOURS[path],
            markersize=2,
            alpha=0.35,
            label="perceived, sense frames",
        )
        for i in range(pooled.size):
            ax.plot(
                [pooled.t_start_s[i], pooled.t_end_s[i]],
                [pooled.perceived_tau_s[i]] * 2,
                color=_COLOURS[path],
                linewidth=2.5,
                label="perceived, pooled per sense phase" if i == 0 else None,
            )
        ax.set_title(
            f"{path.value}: median error {pct(median(err_plain))} -> {pct(median(err_spa))}",
            fontsize=10,
        )
        ax.set_xlabel("t [s]")
        ax.grid(visible=True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("tau [s]")
    save_figure(fig, out_dir / "fig3.6.png", tight=False)
    x = median(np.concatenate(before))
    y = median(np.concatenate(after))
    x_windows = median(np.concatenate(pooled_only))
    x_turn = median(np.concatenate(before[1:]))
    y_turn = median(np.concatenate(after[1:]))
    change = (y - x) / x if x > 0 else math.nan
    change_turn = (y_turn - x_turn) / x_turn if x_turn > 0 else math.nan
    if y < x:
        sentence = (
            f"SPA reduces the median perceived-vs-geometric tau error from {pct(x)} to "
            f"{pct(y)} ({-100 * change:.0f}% lower)"
        )
    else:
        sentence = (
            f"SPA does not reduce the median perceived-vs-geometric tau error: {pct(x)} "
            f"without, {pct(y)} with ({100 * change:+.0f}%)"
        )
    measured = (
        f"{sentence}, over the three paths (no SPA: every frame; SPA: every sense phase's "
        f"pooled value vs the mean geometric tau of its frames; alpha = {spa.alpha_s:g} s "
        f"= {n_sense} frames, beta = {spa.beta_s:g} s = {n_act} frames). Turning paths "
        f"only: {pct(x_turn)} -> {pct(y_turn)} ({-100 * change_turn:.0f}% lower). Per "
        f"path: {'; '.join(lines)}. Pooling the continuous runs over the same windows "
        f"without the cycle gives {pct(x_windows)}: the rest of the gain is from sensing "
        f"only on straight segments. Agree if the error at least halves on the turning "
        f"paths"
    )
    return [
        Claim(
            "ttt-spa",
            "ch. 3.2.1, fig. 3.6",
            "with Algorithm 1 (alpha = 0.4 s, beta = 0.25 s) a great improvement in the "
            "estimation of time-to-transit is made; perceived TTT becomes a justified proxy "
            "for the geometric one",
            measured,
            verdict(y_turn <= (1.0 - _GREAT_MIN) * x_turn),
        )
    ]


def studies(session: Session) -> tuple[Study, ...]:
    """The studies of figs. 3.4, 3.5 and 3.6, sharing the simulations of ``session``."""
    return (
        Study(
            "fig3.4",
            "Thesis fig. 3.4: geometric and perceived TTT of one feature, three paths, no SPA",
            functools.partial(_fig3_4, session),
            ("fig3.4.png",),
        ),
        Study(
            "fig3.5",
            "Thesis fig. 3.5: geometric vs perceived TTT, no SPA",
            functools.partial(_fig3_5, session),
            ("fig3.5.png",),
        ),
        Study(
            "fig3.6",
            "Thesis fig. 3.6: geometric vs perceived TTT with the Sense-Perceive-Act cycle",
            functools.partial(_fig3_6, session),
            ("fig3.6.png",),
        ),
    )
