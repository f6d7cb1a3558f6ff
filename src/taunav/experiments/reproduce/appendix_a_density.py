"""Appendix A, feature density (theory): figs. A.4-A.6.

The wrong-match probability xi(N) (Perlin smooth-steps), the worst-case control error eps(N) of
Tau Balancing and Single Wall for different gains (with the corrected 1/sqrt(N) form of erratum
E9 and a Monte Carlo check of it) and eps(N) for different xi(N), from
:mod:`taunav.theory.density`.
"""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING

import numpy as np

from taunav.experiments.reproduce.figures import new_figure, save_figure
from taunav.experiments.reproduce.registry import Claim, Study, verdict
from taunav.theory.density import (
    ControlLaw,
    WorstCase,
    WrongMatchModel,
    control_error,
    monte_carlo_control_error,
    optimal_feature_count,
)

if TYPE_CHECKING:
    from pathlib import Path

__all__ = ["studies"]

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
    fig = new_figure(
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
    save_figure(fig, out_dir / "figA.4.png")
    return [
        Claim(
            "figA.4-probability",
            "app. A, fig. A.4",
            "0 <= xi(N) <= 1 for every N, growing with the number of features up to N_max = 100",
            f"{len(_MODELS)} smooth-steps sampled at {n.size} N: in [0, 1] and non-decreasing: "
            f"{ok}",
            verdict(ok),
        )
    ]


def _figA_5(out_dir: Path, *, fast: bool) -> list[Claim]:  # noqa: N802  (thesis figure id)
    n = np.linspace(0.5, 99.5, 400 if fast else 4000)
    gains = (0.5, 1.0, 2.0)
    model = _MODELS[0]
    fig = new_figure(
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
    save_figure(fig, out_dir / "figA.5.png")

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
            verdict(increasing and tightens),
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
            verdict(worst < 2e-3),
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
            verdict(abs(slope + 1.0) < 0.1),
            corrected=(
                f"+-3 sigma (a standard deviation): eps_Tb = 6 k sigma0 / sqrt(N), slope -0.5; "
                f"measured {slope:.3f}; quantiles below that bound: "
                f"{bool(np.all(quantiles <= bound))}"
            ),
            corrected_verdict=verdict(abs(slope + 0.5) < 0.05 and bool(np.all(quantiles <= bound))),
            erratum="E9",
        )
    )
    return claims


def _figA_6(out_dir: Path, *, fast: bool) -> list[Claim]:  # noqa: N802  (thesis figure id)
    n = np.linspace(0.5, 99.5, 400 if fast else 4000)
    fig = new_figure(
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
    save_figure(fig, out_dir / "figA.6.png")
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
            verdict(spread < 0.02 and distinct),
        )
    ]


def studies() -> tuple[Study, ...]:
    """The studies of appendix A's theory: figs. A.4, A.5 and A.6."""
    return (
        Study("figA.4", "Thesis fig. A.4: wrong-match probability xi(N)",
              _figA_4, ("figA.4.png",)),
        Study("figA.5", "Thesis fig. A.5: control error eps(N) for different k",
              _figA_5, ("figA.5.png",)),
        Study("figA.6", "Thesis fig. A.6: eps(N) for different xi(N)",
              _figA_6, ("figA.6.png",)),
    )  # fmt: skip
