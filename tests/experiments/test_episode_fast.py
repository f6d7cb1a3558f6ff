"""sim.skip_unused_frames: act-phase frames are physics only, decisions stay the same."""

from __future__ import annotations

import csv

import pytest

from taunav.errors import ConfigError
from taunav.experiments.episode import RunConfig, SimConfig, run_config, run_episode
from taunav.perception.flow import FeatureTracker
from taunav.sim.renderer import MipFilter

LOW_RES = {"camera.width_px": 188, "camera.height_px": 120, "camera.rate_hz": 30.0}
SHORT = {**LOW_RES, "sim.time_limit_s": 6.0}


def trajectory(out) -> list[dict[str, str]]:
    with (out / "trajectory.csv").open(encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def count_updates(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    calls = [0]
    update = FeatureTracker.update

    def counted(self: FeatureTracker, frame, stamp_s):  # type: ignore[no-untyped-def]
        calls[0] += 1
        return update(self, frame, stamp_s)

    monkeypatch.setattr(FeatureTracker, "update", counted)
    return calls


def test_thesis_tracker_gives_the_same_run_with_and_without_skipping(tmp_path, monkeypatch) -> None:
    # The thesis tracker detects afresh on every frame, so a flow field depends on its two
    # frames only: skipping the act frames (that the controller ignores) cannot change a single
    # decision, and the trajectories must agree bit for bit.
    calls = count_updates(monkeypatch)
    rows = {}
    updates = {}
    for skip in (False, True):
        config = run_config({**SHORT, "perception.mode": "thesis", "sim.skip_unused_frames": skip})
        out = tmp_path / str(skip)
        calls[0] = 0
        run_episode("corridor", seed=1, config=config, out_dir=out, plots=False)
        rows[skip] = trajectory(out)
        updates[skip] = calls[0]
    assert rows[True] == rows[False]
    assert len(rows[True]) == 181  # 6 s at 30 Hz, plus the reset frame
    # At 30 Hz a cycle is 12 sense + 8 act frames (alpha 0.4 s, beta 0.25 s rounded up by the
    # controller's clock): 7 act frames per cycle are skipped, about a third of them all.
    assert updates[False] == 181
    assert 0.55 * 181 < updates[True] < 0.75 * 181


def test_default_tracker_still_drives_the_corridor_when_skipping(tmp_path) -> None:
    config = run_config({**LOW_RES, "sim.time_limit_s": 40.0})
    assert config.sim.skip_unused_frames
    metrics = run_episode("corridor", seed=3, config=config, out_dir=tmp_path, plots=False)
    assert metrics.success, metrics
    assert metrics.min_clearance_m > 0.3
    rows = trajectory(tmp_path)
    assert len(rows) == metrics.frames
    assert {r["phase"] for r in rows} == {"sense", "act"}


def test_skip_option_is_validated() -> None:
    with pytest.raises(ConfigError, match=r"sim\.skip_unused_frames"):
        run_config({"sim.skip_unused_frames": "sometimes"})
    with pytest.raises(ConfigError, match=r"sim\.skip_unused_frames"):
        SimConfig(skip_unused_frames=1)  # type: ignore[arg-type]


def test_mip_filter_option_reaches_the_renderer(monkeypatch) -> None:
    import taunav.experiments.episode as episode_module  # noqa: PLC0415

    seen = []
    real = episode_module.Renderer

    def recording(world, camera, *, options):  # type: ignore[no-untyped-def]
        seen.append(options.mip_filter)
        return real(world, camera, options=options)

    monkeypatch.setattr(episode_module, "Renderer", recording)
    config = run_config({**LOW_RES, "sim.time_limit_s": 1.0, "sim.mip_filter": "nearest"})
    assert config.sim.mip_filter is MipFilter.NEAREST
    metrics = run_episode("corridor", seed=0, config=config)
    assert metrics.frames == 31
    assert seen == [MipFilter.NEAREST]
    assert RunConfig().sim.mip_filter is MipFilter.LINEAR_U  # quality stays the default
    with pytest.raises(ConfigError, match=r"sim\.mip_filter"):
        run_config({"sim.mip_filter": "bicubic"})
