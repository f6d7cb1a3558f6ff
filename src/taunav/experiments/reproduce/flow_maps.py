"""Figs. 5.6, 8.1, 8.4, 8.11, 8.15: where the flow and the taus lie, measured in the bundled worlds.

The thesis shows the averaged optical-flow distribution over 8 (top) and 5 (bottom) regions
typical of a straight corridor (fig. 8.1), a turn ahead (8.4), a single wall (8.11) and a
central object (8.15), and the features of a moving robot coloured by tau (fig. 5.6). Here each
scene is a **straight drive** at ``robot.speed_mps`` (0.5 m/s) from a chosen pose in a bundled
world, every frame pair (no rotation, so no sense and act phases to pick), through the
pipeline's flow stage and :class:`taunav.perception.maps.FlowMaps`:

========================  =================  ===============================================
scene                     world              start (x, y, heading), drive
========================  =================  ===============================================
straight corridor         corridor           (0, -6 m, 90 deg), 3 s: 1.5 m up the centreline
turn ahead                l-turn             (7.156, 4.5 m, 90 deg), 1.5 s: to 0.56 m before
                                             the inner corner (y = 5.806 m), opening on the left
single wall               single-wall        (0, -6 m, 90 deg), 3 s, the wall 0.92 m on the left
central object            central-obstacle   (0, 4 m, 90 deg), 2 s: the box face 3.7 m -> 2.7 m
========================  =================  ===============================================

Fast mode halves the image (376 x 240) and the drives; the full figures use the default camera.
The claims are measured from the numbers (:func:`pair_imbalance` and friends), never written in
advance: balanced mirror pairs in the corridor, the imbalance and a centre tau of seconds before
the turn, one empty side for a single wall, a small centre tau for the object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final, Protocol

import numpy as np

from taunav.config import run_config
from taunav.experiments.maps import MapSet, drive_straight, maps_of_drive
from taunav.experiments.reproduce.figures import new_figure, save_figure
from taunav.experiments.reproduce.registry import Claim, Study, verdict
from taunav.perception.roi import RoiLayout
from taunav.sim.ground_truth import geometric_tau_s
from taunav.sim.world import Pose2D

if TYPE_CHECKING:
    from collections.abc import Sequence
    from pathlib import Path

    from taunav.config.run import RunConfig
    from taunav.perception.maps import FlowMapsResult, RegionStats
    from taunav.types import FlowField

__all__ = [
    "SCENES",
    "MapScene",
    "Scenes",
    "empty_side",
    "mirror_pairs",
    "pair_imbalance",
    "spearman",
    "studies",
]

#: Most a mirror pair may differ, |a - b| / (a + b), to count as balanced.
BALANCED_MAX: Final = 0.10
#: Least the outer pair must differ before a turn to count as unbalanced.
UNBALANCED_MIN: Final = 0.25
#: Largest share of the other side's features an "empty" side may hold.
EMPTY_SHARE_MAX: Final = 0.05
#: "Of the order of some seconds" (ch. 8.2): a centre tau at most this, seconds.
SOME_SECONDS_S: Final = 10.0
#: Least rank correlation of feature tau and distance for tau to be "a proxy for distance".
PROXY_RHO_MIN: Final = 0.8


@dataclass(frozen=True)
class MapScene:
    """One scene: a straight drive in a bundled world.

    Attributes:
        key: Short name.
        world: Bundled world id.
        start: Start pose (x, y in metres, heading in radians).
        duration_s: Drive length at full resolution, seconds (fast mode: half).
        label: What the thesis calls it.
    """

    key: str
    world: str
    start: Pose2D
    duration_s: float
    label: str


_NORTH = math.pi / 2.0
SCENES: Final = {
    "corridor": MapScene("corridor", "corridor", Pose2D(0.0, -6.0, _NORTH), 3.0,
                         "straight corridor"),
    "turn": MapScene("turn", "l-turn", Pose2D(7.156, 4.5, _NORTH), 1.5, "turn ahead (left)"),
    "wall": MapScene("wall", "single-wall", Pose2D(0.0, -6.0, _NORTH), 3.0,
                     "single wall (left)"),
    "object": MapScene("object", "central-obstacle", Pose2D(0.0, 4.0, _NORTH), 2.0,
                       "central object"),
}  # fmt: skip
#: Near face of the central-obstacle world's box (centre y = 8 m, 0.6 m deep), metres.
_BOX_FACE_Y_M: Final = 7.7


def scene_config(*, fast: bool) -> RunConfig:
    """The run configuration of the scenes: defaults, half-size camera in fast mode."""
    if fast:
        return run_config({"camera.width_px": 376, "camera.height_px": 240})
    return run_config()


def _layouts() -> tuple[RoiLayout, RoiLayout]:
    return RoiLayout.preset("eight"), RoiLayout.preset("reference")


class Scenes:
    """A memo of the scenes' maps, shared by the five studies (each drive runs once)."""

    def __init__(self) -> None:
        self._maps: dict[tuple[str, bool], MapSet] = {}
        self._proxy: dict[bool, tuple[np.ndarray, np.ndarray]] = {}

    def maps(self, key: str, *, fast: bool) -> MapSet:
        """The eight- and five-region maps of scene ``key`` (layout order: eight, reference)."""
        memo = (key, fast)
        if memo not in self._maps:
            self._drive(key, fast=fast)
        return self._maps[memo]

    def proxy(self, *, fast: bool) -> tuple[np.ndarray, np.ndarray]:
        """Per-feature (perceived tau, geometric tau) of the corridor drive, seconds."""
        if fast not in self._proxy:
            self._drive("corridor", fast=fast)
        return self._proxy[fast]

    def _drive(self, key: str, *, fast: bool) -> None:
        scene = SCENES[key]
        config = scene_config(fast=fast)
        duration = scene.duration_s / 2.0 if fast else scene.duration_s
        speed = config.robot.speed_mps
        perceived: list[np.ndarray] = []
        geometric: list[np.ndarray] = []
        flows: list[tuple[FlowField, dict[str, object]]] = []
        point = ((config.camera.width_px - 1) / 2.0, (config.camera.height_px - 1) / 2.0)
        for index, (flow, info) in enumerate(
            drive_straight(scene.world, start=scene.start, duration_s=duration, config=config)
        ):
            flows.append((flow, info))
            if key == "corridor" and index % 6 == 5:
                perceived_s, geometric_s = _feature_truth(flow, info, speed, point)
                perceived.append(perceived_s)
                geometric.append(geometric_s)
        self._maps[key, fast] = maps_of_drive(
            flows, config=config, layouts=_layouts(), source=scene.world
        )
        if key == "corridor":
            self._proxy[fast] = (
                np.concatenate(perceived) if perceived else np.empty(0),
                np.concatenate(geometric) if geometric else np.empty(0),
            )


def _feature_truth(
    flow: FlowField, info: dict[str, object], speed_mps: float, point: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """Perceived |tau| of each feature and the geometric tau (eq. 3.2) of the point it sees."""
    from taunav.perception.tau import tau_from_flow  # noqa: PLC0415

    taus = tau_from_flow(flow, principal_point_px=point)
    truth = info["ground_truth"]()  # type: ignore[operator]
    points = truth.world_point(flow.x_px[taus.valid], flow.y_px[taus.valid])
    hit = np.isfinite(points).all(axis=1)  # NaN where the ray sees the sky
    geometric = geometric_tau_s(info["pose"], speed_mps, points[hit])  # type: ignore[arg-type]
    perceived = taus.tau_s[hit]
    ahead = geometric > 0.0
    return perceived[ahead], geometric[ahead]


def pair_imbalance(a: float, b: float) -> float:
    """|a - b| / (a + b): 0 for a balanced pair, 1 when one side is 0; NaN if either is missing."""
    if not (math.isfinite(a) and math.isfinite(b)) or a + b <= 0.0:
        return math.nan
    return abs(a - b) / (a + b)


def mirror_pairs(regions: Sequence[RegionStats]) -> list[tuple[RegionStats, RegionStats]]:
    """Regions paired with their mirror image about the vertical centre line, outermost first."""
    pairs = []
    for region in regions:
        x0, _y0, x1, _y1 = region.rect
        if x1 > 0.5 + 1e-9:
            continue
        for other in regions:
            ox0, oy0, ox1, oy1 = other.rect
            mirrored = math.isclose(ox0, 1.0 - x1, abs_tol=1e-9) and math.isclose(
                ox1, 1.0 - x0, abs_tol=1e-9
            )
            if mirrored and other is not region and (oy0, oy1) == region.rect[1::2]:
                pairs.append((region, other))
    return sorted(pairs, key=lambda pair: pair[0].rect[0])


def empty_side(regions: Sequence[RegionStats]) -> tuple[str, float, float]:
    """Which half of the image has fewer features, and features per frame on (that, other) side.

    Regions wholly left (x1 <= 0.5) or right (x0 >= 0.5) of the centre line count; a region
    across it (the centre) does not.
    """
    left = sum(r.features_per_frame for r in regions if r.rect[2] <= 0.5 + 1e-9)
    right = sum(r.features_per_frame for r in regions if r.rect[0] >= 0.5 - 1e-9)
    return ("right", right, left) if right <= left else ("left", left, right)


def spearman(a: np.ndarray, b: np.ndarray) -> float:
    """Spearman's rank correlation of two samples (no ties expected: continuous values)."""
    if a.size < 3:
        return math.nan
    rank_a = np.argsort(np.argsort(a)).astype(np.float64)
    rank_b = np.argsort(np.argsort(b)).astype(np.float64)
    return float(np.corrcoef(rank_a, rank_b)[0, 1])


def _pairs_text(result: FlowMapsResult) -> tuple[str, float]:
    """The mirror pairs' imbalances as text, and the worst of the pairs away from the centre.

    A pair whose inner edges meet at the vertical centre line (the eight layout's
    centre_left / centre_right) straddles the focus of expansion, where the flow is a few px/s
    and a relative difference is noise: it is reported, not counted (the thesis treats the
    centre as the region whose tau is "not available or very high").
    """
    worst = 0.0
    parts = []
    for a, b in mirror_pairs(result.regions):
        flow = pair_imbalance(a.flow_mean_pxps, b.flow_mean_pxps)
        tau = pair_imbalance(a.tau_mean_s, b.tau_mean_s)
        at_centre = a.rect[2] >= 0.5 - 1e-9
        if not at_centre:
            worst = max(
                worst, flow if math.isfinite(flow) else 1.0, tau if math.isfinite(tau) else 1.0
            )
        note = " (at the centre line, not counted)" if at_centre else ""
        parts.append(f"{a.name}/{b.name} |v| {flow:.3f}, tau {tau:.3f}{note}")
    return f"{result.layout}: " + "; ".join(parts), worst


def _scene_caption(scene: MapScene, maps: MapSet, *, fast: bool) -> str:
    result = maps.results[1]
    duration = scene.duration_s / 2.0 if fast else scene.duration_s
    return (
        f"World {scene.world}: straight drive at 0.5 m/s from (x, y) = ({scene.start.x_m:g}, "
        f"{scene.start.y_m:g}) m heading 90 deg for {duration:g} s ({result.frames} flow fields, "
        f"{result.width_px}x{result.height_px} px, FeatureTracker tracked mode). Left: the "
        "averaged flow field (mean flow vector of each image cell, arrows scaled to fit) with "
        "the regions; right: per region, mean flow magnitude (bars) and the pooled taus' "
        "trimmed mean +- standard deviation (thesis 5.2 filter). Top: 8 regions; bottom: 5."
    )


def _distribution_figure(out_dir: Path, figure_id: str, scene: MapScene, maps: MapSet, *,
                         fast: bool) -> None:  # fmt: skip
    from taunav.experiments.maps_plots import draw_flow_field, draw_region_bars  # noqa: PLC0415

    fig = new_figure(
        2,
        title=f"Thesis fig. {figure_id[3:]}: averaged optical-flow distribution, {scene.label}",
        caption=_scene_caption(scene, maps, fast=fast),
        width_in=5.6,
        height_in=7.6,
    )
    axes = fig.subplots(2, 2, width_ratios=[1.4, 1.0])
    for row, (layout, result) in enumerate(zip(maps.layouts, maps.results, strict=True)):
        draw_flow_field(axes[row][0], result, layout)
        axes[row][0].set_title(f"{len(layout.regions)} regions ({layout.name})", fontsize=9)
        draw_region_bars(axes[row][1], result)
    save_figure(fig, out_dir / f"{figure_id}.png")


def _fig8_1(scenes: Scenes, out_dir: Path, *, fast: bool) -> list[Claim]:
    maps = scenes.maps("corridor", fast=fast)
    _distribution_figure(out_dir, "fig8.1", SCENES["corridor"], maps, fast=fast)
    texts, worst = zip(*(_pairs_text(r) for r in maps.results), strict=True)
    five = maps.results[1]
    sides = [r for r in five.regions if r.name != "centre"]
    side_taus = [r.tau_mean_s for r in sides]
    centre = five.region("centre").tau_mean_s
    sides_ok = all(math.isfinite(t) for t in side_taus)
    centre_ok = not math.isfinite(centre) or centre >= 3.0 * max(side_taus)
    return [
        Claim(
            "fig8.1-balance",
            "ch. 8.1, fig. 8.1",
            "in a straight corridor the distribution of the optical flow field is balanced "
            "(symmetrical), with 8 and with 5 regions",
            f"mirror-pair imbalance |a - b| / (a + b) of mean |v| and of tau: {'; '.join(texts)}"
            f"; balanced means every pair off the centre line <= {BALANCED_MAX:g}, worst "
            f"{max(worst):.3f}",
            verdict(max(worst) <= BALANCED_MAX),
        ),
        Claim(
            "fig8.1-centre",
            "ch. 8.1",
            "tau values come from every region but the central one, whose tau is not "
            "available or very high",
            f"5 regions: side taus {', '.join(f'{t:.2f}' for t in side_taus)} s; centre "
            f"{'missing' if not math.isfinite(centre) else f'{centre:.2f} s'} (very high = at "
            f"least 3x the largest side tau, {3.0 * max(side_taus):.2f} s)",
            verdict(sides_ok and centre_ok),
        ),
    ]


def _fig8_4(scenes: Scenes, out_dir: Path, *, fast: bool) -> list[Claim]:
    maps = scenes.maps("turn", fast=fast)
    corridor = scenes.maps("corridor", fast=fast).results[1]
    _distribution_figure(out_dir, "fig8.4", SCENES["turn"], maps, fast=fast)
    five = maps.results[1]
    far_left, far_right = five.region("far_left"), five.region("far_right")
    flow = pair_imbalance(far_left.flow_mean_pxps, far_right.flow_mean_pxps)
    tau = pair_imbalance(far_left.tau_mean_s, far_right.tau_mean_s)
    base = pair_imbalance(
        corridor.region("far_left").flow_mean_pxps, corridor.region("far_right").flow_mean_pxps
    )
    # The opening is on the left: that side sees the far wall of the new corridor, slower flow.
    opening_slower = far_left.flow_mean_pxps < far_right.flow_mean_pxps
    centre = five.region("centre").tau_mean_s
    corridor_centre = corridor.region("centre").tau_mean_s
    centre_ok = (
        math.isfinite(centre)
        and centre <= SOME_SECONDS_S
        and (not math.isfinite(corridor_centre) or centre < corridor_centre / 2.0)
    )
    eight_text, _ = _pairs_text(maps.results[0])
    return [
        Claim(
            "fig8.4-imbalance",
            "ch. 8.2, fig. 8.4",
            "a robot ready to turn sees a suddenly unbalanced optical flow field",
            f"far_left/far_right imbalance of mean |v| {flow:.3f} (|v| "
            f"{far_left.flow_mean_pxps:.1f} vs {far_right.flow_mean_pxps:.1f} px/s, slower on "
            "the opening's side: "
            f"{opening_slower}), of tau {tau:.3f}; the corridor's |v| imbalance {base:.3f}; "
            f"unbalanced means >= {UNBALANCED_MIN:g}. {eight_text}",
            verdict(flow >= UNBALANCED_MIN and opening_slower),
        ),
        Claim(
            "fig8.4-centre",
            "ch. 8.2",
            "before a turn the central region gives a small tau, of the order of some seconds",
            f"centre tau {centre:.2f} s (corridor: {corridor_centre:.2f} s); small means "
            f"<= {SOME_SECONDS_S:g} s and under half the corridor's",
            verdict(centre_ok),
        ),
    ]


def _fig8_11(scenes: Scenes, out_dir: Path, *, fast: bool) -> list[Claim]:
    maps = scenes.maps("wall", fast=fast)
    _distribution_figure(out_dir, "fig8.11", SCENES["wall"], maps, fast=fast)
    texts = []
    ok = True
    for result in maps.results:
        side, few, many = empty_side(result.regions)
        share = few / many if many > 0 else math.nan
        empty_regions = [
            r for r in result.regions
            if (r.rect[0] >= 0.5 - 1e-9 if side == "right" else r.rect[2] <= 0.5 + 1e-9)
        ]  # fmt: skip
        full_regions = [
            r for r in result.regions
            if (r.rect[2] <= 0.5 + 1e-9 if side == "right" else r.rect[0] >= 0.5 - 1e-9)
        ]  # fmt: skip
        no_tau = all(not math.isfinite(r.tau_mean_s) for r in empty_regions)
        outer_tau = math.isfinite(full_regions[0 if side == "right" else -1].tau_mean_s)
        ok = ok and math.isfinite(share) and share <= EMPTY_SHARE_MAX and no_tau and outer_tau
        texts.append(
            f"{result.layout}: {side} side {few:.1f} features per frame vs {many:.1f} "
            f"(share {share:.3f}), its regions without a tau: {no_tau}, the outer region of "
            f"the wall's side has a tau: {outer_tau}"
        )
    return [
        Claim(
            "fig8.11-empty-side",
            "ch. 8.3, fig. 8.11",
            "with a single wall, features are detected only on one side of the image (the "
            "thesis's figure: the right; the bundled wall is on the left)",
            "; ".join(texts) + f"; empty means a share <= {EMPTY_SHARE_MAX:g} and no tau",
            verdict(ok),
        ),
    ]


def _fig8_15(scenes: Scenes, out_dir: Path, *, fast: bool) -> list[Claim]:
    scene = SCENES["object"]
    maps = scenes.maps("object", fast=fast)
    corridor = scenes.maps("corridor", fast=fast).results[1]
    _distribution_figure(out_dir, "fig8.15", scene, maps, fast=fast)
    five = maps.results[1]
    centre = five.region("centre")
    duration = scene.duration_s / 2.0 if fast else scene.duration_s
    speed = scene_config(fast=fast).robot.speed_mps
    # Mean geometric time to the box face over the drive: the distance falls linearly.
    start_gap = _BOX_FACE_Y_M - scene.start.y_m
    geometric = (start_gap - speed * duration / 2.0) / speed
    corridor_centre = corridor.region("centre").tau_mean_s
    small = math.isfinite(centre.tau_mean_s) and (
        not math.isfinite(corridor_centre) or centre.tau_mean_s < corridor_centre / 2.0
    )
    error = (centre.tau_mean_s - geometric) / geometric
    text, worst = _pairs_text(five)
    return [
        Claim(
            "fig8.15-centre",
            "ch. 8.4, fig. 8.15",
            "a central object gives a small tau in the central region: an indicator of an "
            "obstacle ahead, not an accurate time",
            f"centre tau {centre.tau_mean_s:.2f} +- {centre.tau_spread_s:.2f} s from "
            f"{centre.tau_samples} samples (corridor: {corridor_centre:.2f} s); geometric time "
            f"to the box face {geometric:.2f} s, error {100.0 * error:+.0f}%; small means under "
            "half the corridor's",
            verdict(small),
        ),
        Claim(
            "fig8.15-symmetric",
            "ch. 8.4",
            "an object in the middle of a corridor, the robot centred: the field stays "
            "symmetric, so Tau Balancing alone does not steer away",
            f"mirror-pair imbalance {text}; symmetric means every pair <= {BALANCED_MAX:g}",
            verdict(worst <= BALANCED_MAX),
        ),
    ]


def _fig5_6(scenes: Scenes, out_dir: Path, *, fast: bool) -> list[Claim]:
    from taunav.experiments.maps_plots import draw_keypoints  # noqa: PLC0415

    scene = SCENES["corridor"]
    maps = scenes.maps("corridor", fast=fast)
    perceived, geometric = scenes.proxy(fast=fast)
    result, layout = maps.results[1], maps.layouts[1]
    fig = new_figure(
        2,
        title="Thesis fig. 5.6: features of a moving robot coloured by tau",
        caption=(
            _scene_caption(scene, maps, fast=fast).split(" Left:")[0]
            + ". Left: the keypoint map, every kept feature of the drive at its image position "
            "coloured by its tau (red = small = near, white = large); right: each feature's "
            "perceived |tau| (eq. 3.7) against the geometric tau of the point it sees (eq. 3.2, "
            "from the simulator), every sixth frame."
        ),
        width_in=5.6,
        height_in=4.6,
    )
    left, right = fig.subplots(1, 2)
    draw_keypoints(left, fig, result, layout)
    left.set_title("keypoint map, 5 regions", fontsize=9)
    right.loglog(geometric, perceived, ".", markersize=2, alpha=0.4)
    if geometric.size:
        low, high = float(np.min(geometric)), float(np.max(geometric))
        right.plot([low, high], [low, high], color="black", linewidth=0.8, label="equal")
        right.legend(fontsize=7)
    right.set_xlabel("geometric tau of the feature's point [s]")
    right.set_ylabel("perceived feature tau |tau| [s]")
    right.set_title("tau as a proxy for distance", fontsize=9)
    save_figure(fig, out_dir / "fig5.6.png")
    rho = spearman(perceived, geometric)
    ratio = perceived / geometric if geometric.size else np.empty(0)
    median_error = float(np.median(np.abs(ratio - 1.0))) if ratio.size else math.nan
    return [
        Claim(
            "fig5.6-proxy",
            "ch. 5.2, fig. 5.6",
            "the TTT of a feature can be used as a proxy for distance",
            f"{perceived.size} features: Spearman rank correlation of perceived and geometric "
            f"tau {rho:.3f}; median |perceived / geometric - 1| = {100.0 * median_error:.0f}%; "
            f"a proxy means rho >= {PROXY_RHO_MIN:g}",
            verdict(math.isfinite(rho) and rho >= PROXY_RHO_MIN),
        ),
    ]


class _SceneStudy(Protocol):
    def __call__(self, scenes: Scenes, out_dir: Path, *, fast: bool) -> list[Claim]: ...


class _Bound:
    """A scene study bound to the shared memo: a StudyFunction."""

    def __init__(self, function: _SceneStudy, scenes: Scenes) -> None:
        self._function = function
        self._scenes = scenes

    def __call__(self, out_dir: Path, *, fast: bool) -> list[Claim]:
        return self._function(self._scenes, out_dir, fast=fast)


def studies(scenes: Scenes | None = None) -> tuple[Study, ...]:
    """The flow-map studies: figs. 5.6, 8.1, 8.4, 8.11, 8.15, sharing one memo of drives."""
    memo = Scenes() if scenes is None else scenes

    def bind(function: _SceneStudy) -> _Bound:
        return _Bound(function, memo)

    return (
        Study("fig5.6", "Thesis fig. 5.6: features coloured by tau in a corridor (keypoint map)",
              bind(_fig5_6), ("fig5.6.png",)),
        Study("fig8.1", "Thesis fig. 8.1: averaged flow distribution, straight corridor (8/5 ROIs)",
              bind(_fig8_1), ("fig8.1.png",)),
        Study("fig8.4", "Thesis fig. 8.4: averaged flow distribution before a turn (8/5 ROIs)",
              bind(_fig8_4), ("fig8.4.png",)),
        Study("fig8.11", "Thesis fig. 8.11: averaged flow distribution, single wall (8/5 ROIs)",
              bind(_fig8_11), ("fig8.11.png",)),
        Study("fig8.15", "Thesis fig. 8.15: averaged flow distribution, central object (8/5 ROIs)",
              bind(_fig8_15), ("fig8.15.png",)),
    )  # fmt: skip
