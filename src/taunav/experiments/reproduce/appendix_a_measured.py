"""Appendix A measured: the region tau error against the number of features (``figA.meas``).

The measurement of :mod:`taunav.experiments.reproduce.lagrangian.density`, its spread and power
law (:mod:`~taunav.experiments.reproduce.lagrangian.spread`) against the printed 1/N and the
corrected 1/sqrt(N) of erratum E9, the bias of a single feature's tau and the rate of wrong
matches against the feature count.
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.experiments.reproduce.figures import LAGRANGIAN_HEIGHT_IN, new_figure, save_figure
from taunav.experiments.reproduce.lagrangian.common import FloatArray, median, pct
from taunav.experiments.reproduce.lagrangian.density import DensityConfig, DensitySamples
from taunav.experiments.reproduce.lagrangian.spread import (
    PowerLawFit,
    SizeSpread,
    fit_power_law,
    pipeline_min_features,
    spread_by_size,
)
from taunav.experiments.reproduce.registry import Claim, Study, verdict
from taunav.perception import TauFilterConfig

if TYPE_CHECKING:
    from pathlib import Path

    from taunav.experiments.reproduce.lagrangian.session import Session

__all__ = ["studies"]

_SLOPE_TOLERANCE: Final = 0.15
#: A single-feature relative error above this is far outside any normal model's reach.
_HEAVY_TAIL: Final = 5.0


def _fig_a_measured(session: Session, out_dir: Path, *, fast: bool) -> list[Claim]:
    samples = session.density(fast=fast)
    config = DensityConfig.fast() if fast else DensityConfig()
    n_min = pipeline_min_features(TauFilterConfig())
    spread = spread_by_size(samples)
    inside = spread.n_features >= n_min
    fit = fit_power_law(
        spread.n_features[inside], spread.spread[inside], groups=spread.density[inside]
    )
    fit_robust = fit_power_law(
        spread.n_features[inside], spread.robust[inside], groups=spread.density[inside]
    )
    fit_all = fit_power_law(spread.n_features, spread.spread, groups=spread.density)
    cells, natural = _natural_cells(samples, min_features=n_min)
    _draw_density_figure(
        out_dir / "figA.meas.png",
        samples=samples,
        spread=spread,
        fit=fit,
        n_min=n_min,
        cells=cells,
        natural=natural,
        config=config,
    )
    return _density_claims(
        samples,
        spread=spread,
        fits=(fit, fit_robust, fit_all),
        n_min=n_min,
        natural=natural,
        config=config,
    )


def _density_claims(
    samples: DensitySamples,
    *,
    spread: SizeSpread,
    fits: tuple[PowerLawFit, PowerLawFit, PowerLawFit],
    n_min: int,
    natural: PowerLawFit | None,
    config: DensityConfig,
) -> list[Claim]:
    fit, fit_robust, fit_all = fits
    sigma0 = spread.spread[spread.n_features == 1]
    sigma0_robust = spread.robust[spread.n_features == 1]
    singles = np.abs(samples.error[samples.n_features == 1])
    worst = float(np.max(singles)) if singles.size else math.nan
    natural_text = (
        f"; over each region's natural feature count (which the density varies, confounded "
        f"with where the features are) the RMS error has slope {natural.slope:.2f} +- "
        f"{natural.slope_stderr:.2f}"
        if natural is not None
        else ""
    )
    used = spread.n_features >= n_min
    measured = (
        f"spread (RMS about each region's mean) of the relative region tau error vs the number "
        f"of features n, fitted over n >= {n_min} (the fewest the pipeline reports a region tau "
        f"from: min_count 10 after the 15% trim) on {int(spread.samples[used].sum())} region "
        f"taus, {samples.densities.size} densities p = {samples.densities.tolist()}: slope "
        f"{fit.slope:.3f} +- {fit.slope_stderr:.3f}. Robust spread (central 68% half-range): "
        f"slope {fit_robust.slope:.3f} +- {fit_robust.slope_stderr:.3f}, shallower because "
        f"errors within one frame and region are partly shared and do not average out. Over "
        f"all n from 1 the RMS slope is {fit_all.slope:.3f}; single features: RMS "
        f"{pct(median(sigma0))}, robust {pct(median(sigma0_robust))} (median over p), "
        f"largest relative error {worst:.3g}"
        + (
            " - features with almost no flow, a heavy tail the normal model of fig. A.2 does "
            "not have, which the trim removes only from n = 7 on"
            if worst > _HEAVY_TAIL
            else ""
        )
        + natural_text
    )
    xi = samples.wrong_match_fraction
    counts = samples.features_per_field
    ok = np.isfinite(xi)
    grows = bool(ok.sum() >= 3 and _spearman(counts[ok], xi[ok]) > 0.5)
    bias = samples.feature_error_median
    return [
        Claim(
            "figA.meas-slope",
            "app. A, eps(N) (lines 1399-1428)",
            "the control error falls as 1/N: eps_Tb = 6 k sigma0^2 / N, eps_Sw = 3 k sigma0^2 / N "
            "(worst case +-3 sigma^2(N), sigma^2(N) = sigma0^2 / N)",
            f"{measured}; agree if the slope is within {_SLOPE_TOLERANCE} of -1",
            verdict(abs(fit.slope + 1.0) <= _SLOPE_TOLERANCE),
            corrected=(
                f"+-3 sigma(N) = 3 sigma0 / sqrt(N): slope -1/2; measured {fit.slope:.3f} (agree "
                f"if within {_SLOPE_TOLERANCE} of -0.5)"
            ),
            corrected_verdict=verdict(abs(fit.slope + 0.5) <= _SLOPE_TOLERANCE),
            erratum="E9",
        ),
        Claim(
            "figA.meas-unbiased",
            "app. A, fig. A.2",
            "a feature's perceived tau is a random variable with mean tau0, its geometric "
            "time-to-transit",
            "median signed per-feature relative error (perceived - geometric) / geometric: "
            + ", ".join(
                f"p = {p:g}: {100 * b:+.2f}%" for p, b in zip(samples.densities, bias, strict=True)
            )
            + " (agree if every |median| is below 2%)",
            verdict(bool(np.all(np.abs(bias[np.isfinite(bias)]) < 0.02))),
        ),
        Claim(
            "figA.meas-wrong-matches",
            "app. A, fig. A.4",
            "the more features in a wall strip, the more likely a wrong match (xi(N) grows with N)",
            f"tracked features whose world point jumps by more than {config.wrong_match_m:g} m "
            "between frames: "
            + ", ".join(
                f"p = {p:g}: {100 * x:.3f}% of {n:.0f} features/frame"
                for p, x, n in zip(samples.densities, xi, counts, strict=True)
            )
            + " (agree if the rate rises with the feature count: Spearman rho > 0.5); this is "
            "the default tracker with its forward-backward check, on noise-free rendered frames",
            verdict(grows),
        ),
    ]


def _natural_cells(
    samples: DensitySamples, *, min_features: int
) -> tuple[list[tuple[float, int, float, float]], PowerLawFit | None]:
    """RMS error of each region's full feature set per (density, region), and its power law.

    Only fields where the region holds at least ``min_features`` (those the pipeline reports)
    count; a (density, region) cell needs 5 of them.
    """
    cells: list[tuple[float, int, float, float]] = []
    for p in samples.densities:
        for region in range(len(samples.region_names)):
            group = (
                samples.full
                & (samples.density == p)
                & (samples.region == region)
                & (samples.n_region >= min_features)
            )
            if np.count_nonzero(group) >= 5:
                errors = samples.error[group]
                n_median = float(np.median(samples.n_region[group]))
                cells.append((float(p), region, n_median, float(np.sqrt(np.mean(errors**2)))))
    natural = None
    table = np.asarray(cells).reshape(-1, 4)
    # A slope needs more cells than intercepts and more than one feature count.
    if len(cells) > len(samples.region_names) + 1 and np.unique(table[:, 2]).size > 1:
        natural = fit_power_law(table[:, 2], table[:, 3], groups=table[:, 1])
    return cells, natural


def _draw_density_figure(
    path: Path,
    *,
    samples: DensitySamples,
    spread: SizeSpread,
    fit: PowerLawFit,
    n_min: int,
    cells: list[tuple[float, int, float, float]],
    natural: PowerLawFit | None,
    config: DensityConfig,
) -> None:
    fig = new_figure(
        3,
        title="Measured appendix A: region tau error vs features per region",
        caption=f"Straight corridor, Bernoulli walls (0.08 m cells) at x = "
        f"+-{config.half_width_m:g} m, robot at x = {config.lateral_offset_m:g} m driving +y at "
        f"{config.speed_mps:g} m/s; camera {config.camera.width_px}x{config.camera.height_px}; "
        f"default FeatureTracker; regions {', '.join(config.regions)}; region tau = trimmed mean "
        "(15%) of n random features of the region, reference = mean of eq. 3.2 at their exact "
        f"world points. Spread = RMS about each region's mean; the fit uses n >= {n_min} (the "
        "pipeline reports no region tau from fewer; shaded).",
        width_in=4.4,
        height_in=LAGRANGIAN_HEIGHT_IN,
    )
    ax_n, ax_nat, ax_xi = fig.subplots(1, 3)
    colours = _density_colours(samples.densities)
    for p, colour in zip(samples.densities, colours, strict=True):
        mine = spread.density == p
        ax_n.loglog(
            spread.n_features[mine],
            spread.spread[mine],
            "o-",
            color=colour,
            markersize=3,
            linewidth=0.8,
            label=f"p = {p:g}",
        )
    ax_n.axvspan(0.8, n_min, color="0.9", zorder=0)
    n_axis = np.unique(spread.n_features[spread.n_features >= n_min]).astype(np.float64)
    if n_axis.size:
        anchor = float(np.exp(np.mean(fit.intercepts)))
        at_min = anchor * n_axis[0] ** fit.slope
        ax_n.loglog(
            n_axis,
            anchor * n_axis**fit.slope,
            "k-",
            linewidth=2,
            label=f"fit: slope {fit.slope:.2f}",
        )
        ax_n.loglog(n_axis, at_min * (n_axis / n_axis[0]) ** -0.5, "b--", label="1/sqrt(N) (E9)")
        ax_n.loglog(n_axis, at_min * (n_axis / n_axis[0]) ** -1.0, "r:", label="1/N (as printed)")
    ax_n.set_xlabel("features per region N")
    ax_n.set_ylabel("spread of relative region tau error")
    ax_n.grid(visible=True, which="both", alpha=0.3)
    ax_n.legend(fontsize=7)
    if cells:
        table = np.asarray(cells)
        for p, colour in zip(samples.densities, colours, strict=True):
            mine = table[:, 0] == p
            ax_nat.loglog(table[mine, 2], table[mine, 3], "o", color=colour, label=f"p = {p:g}")
    _plain_log_labels(ax_nat)
    ax_nat.set_xlabel("natural features per region (median)")
    ax_nat.set_ylabel("RMS relative region tau error")
    title = "each region's full feature set"
    if natural is not None:
        title += f": slope {natural.slope:.2f} (per-region intercepts)"
    ax_nat.set_title(title, fontsize=9)
    ax_nat.grid(visible=True, which="both", alpha=0.3)
    ax_nat.legend(fontsize=7)
    ax_xi.plot(samples.densities, 100 * samples.wrong_match_fraction, "o-")
    ax_xi.set_xlabel("Bernoulli density p")
    ax_xi.set_ylabel(f"wrong matches (world point jumps > {config.wrong_match_m:g} m) [%]")
    twin = ax_xi.twinx()
    twin.plot(samples.densities, samples.features_per_field, "s--", color="tab:orange")
    twin.set_ylabel("wall features per frame", color="tab:orange")
    ax_xi.grid(visible=True, alpha=0.3)
    save_figure(fig, path, tight=False)


def _plain_log_labels(ax: Any) -> None:
    """Label log axes with plain numbers and no minor labels (they overlap on short ranges)."""
    from matplotlib.ticker import NullFormatter, ScalarFormatter  # noqa: PLC0415

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(ScalarFormatter())
        axis.set_minor_formatter(NullFormatter())


def _density_colours(densities: FloatArray) -> list[Any]:
    from matplotlib import colormaps  # noqa: PLC0415  (heavy; only when drawing)

    cmap = colormaps["viridis"]
    positions = np.linspace(0.1, 0.9, densities.size)
    return [cmap(float(x)) for x in positions]


def _spearman(a: FloatArray, b: FloatArray) -> float:
    """Spearman's rank correlation (no ties expected; ties get arbitrary order)."""
    ra = np.argsort(np.argsort(a)).astype(np.float64)
    rb = np.argsort(np.argsort(b)).astype(np.float64)
    if np.std(ra) == 0.0 or np.std(rb) == 0.0:
        return 0.0
    return float(np.corrcoef(ra, rb)[0, 1])


def studies(session: Session) -> tuple[Study, ...]:
    """The ``figA.meas`` study, measuring through ``session``."""
    return (
        Study(
            "figA.meas",
            "Appendix A measured: region tau error vs features per region",
            functools.partial(_fig_a_measured, session),
            ("figA.meas.png",),
        ),
    )
