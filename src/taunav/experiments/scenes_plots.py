"""Figures of the scene study (:mod:`taunav.experiments.scenes`): confusion matrices, sweeps.

``confusion_<profile>.png``: the pooled confusion of the classifier's raw decision and of the
controller's mode, rows = geometric truth, columns = decided scene, each cell the share of its
row (colour) and the count (text). ``sweep_<profile>.png``: per scene threshold, the macro
recall of the re-classified steps over its values, the configured value and the best marked.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.experiments.maps_plots import new_figure, save_png

if TYPE_CHECKING:
    from collections.abc import Mapping
    from pathlib import Path

    from matplotlib.axes import Axes

__all__ = ["draw_confusion", "write_scene_figures"]


def draw_confusion(ax: Axes, table: Mapping[str, Mapping[str, int]], *, title: str) -> None:
    """One confusion matrix: rows with no step are left out, columns are every scene."""
    rows = [r for r, counts in table.items() if sum(counts.values())]
    cols = list(next(iter(table.values())).keys())
    counts = np.array([[table[r][c] for c in cols] for r in rows], dtype=np.float64)
    totals = counts.sum(axis=1, keepdims=True)
    share = counts / np.maximum(totals, 1.0)
    ax.imshow(share if rows else np.zeros((1, len(cols))), cmap="Blues", vmin=0.0, vmax=1.0,
              aspect="auto")  # fmt: skip
    for i in range(len(rows)):
        for j in range(len(cols)):
            if counts[i, j]:
                colour = "white" if share[i, j] > 0.6 else "black"
                ax.text(j, i, f"{int(counts[i, j])}", ha="center", va="center", fontsize=7,
                        color=colour)  # fmt: skip
    ax.set_xticks(range(len(cols)), cols, rotation=45, ha="right", fontsize=7)
    ax.set_yticks(
        range(len(rows)),
        [f"{r} ({int(t)})" for r, t in zip(rows, totals[:, 0], strict=True)],
        fontsize=7,
    )
    ax.set_xlabel("decided scene")
    ax.set_ylabel("geometric truth (perceive steps)")
    ax.set_title(title, fontsize=9)


def _draw_sweep(ax: Axes, sweep: Mapping[str, Any]) -> None:
    values = np.asarray(sweep["values"], dtype=np.float64)
    shown = values < 100.0  # 1000 = the inner-ratio test switched off: drawn as a note
    ax.plot(values[shown], np.asarray(sweep["scores"])[shown], marker="o", ms=3)
    ax.axvline(sweep["default"], color="grey", ls="--", lw=1, label=f"set {sweep['default']:g}")
    ax.axvline(sweep["best"], color="tab:red", lw=1, label=f"best {sweep['best']:g}")
    if not shown.all():
        off = np.asarray(sweep["scores"])[~shown][0]
        ax.axhline(off, color="tab:green", lw=0.8, ls=":", label=f"test off {off:.2f}")
    ax.set_xlabel(f"scene.{sweep['key']} (s)" if sweep["key"].endswith("_s")
                  else f"scene.{sweep['key']} (ratio)")  # fmt: skip
    ax.set_ylabel("macro recall")
    ax.legend(fontsize=6)


def write_scene_figures(out_dir: Path, document: Mapping[str, Any]) -> list[Path]:
    """The PNGs of every profile of a study document; returns the files written."""
    written = []
    for profile, data in document["profiles"].items():
        pooled = data["pooled"]
        fig = new_figure(12.0, 5.0, title=f"scene classifier vs geometry, sensor.profile={profile}"
                         f", {pooled['steps']} perceive steps")  # fmt: skip
        left, right = fig.subplots(1, 2)
        raw_recall = pooled["macro_recall_classified"]
        mode_recall = pooled["macro_recall_mode"]
        draw_confusion(left, pooled["confusion_classified"],
                       title=f"classify_scene (macro recall {raw_recall:.2f})")  # fmt: skip
        draw_confusion(right, pooled["confusion_mode"],
                       title=f"controller mode (macro recall {mode_recall:.2f})")  # fmt: skip
        path = out_dir / f"confusion_{profile}.png"
        save_png(fig, path)
        written.append(path)
        sweeps = data["sweep"]
        fig = new_figure(3.2 * len(sweeps), 3.0, title=f"scene thresholds, one at a time, "
                         f"sensor.profile={profile} (open loop)")  # fmt: skip
        axes = fig.subplots(1, len(sweeps))
        for ax, sweep in zip(np.atleast_1d(axes), sweeps, strict=True):
            _draw_sweep(ax, sweep)
        path = out_dir / f"sweep_{profile}.png"
        save_png(fig, path)
        written.append(path)
    return written
