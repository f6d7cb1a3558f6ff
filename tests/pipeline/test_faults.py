"""Camera faults through the pipeline: a repeated frame is no measurement (FlowStage)."""

from __future__ import annotations

import numpy as np

from taunav.pipeline import FlowStage

from ..perception.synth import texture, zoom

W, H = 320, 240
DT_S = 1 / 30


def frames(n: int) -> list[np.ndarray]:
    base = texture(np.random.default_rng(3), width_px=W, height_px=H)
    return [zoom(base, 1.02**k) for k in range(n)]


def test_a_repeat_after_a_measurement_gives_no_flow() -> None:
    a, b, c = frames(3)
    stage = FlowStage()
    assert stage.update(a, 0 * DT_S) is None  # the first frame
    moving = stage.update(b, 1 * DT_S)
    assert moving is not None
    assert moving.size > 50
    # A stuck driver: b again, bit for bit, with new stamps: no flow, however long.
    assert stage.update(b.copy(), 2 * DT_S) is None
    assert stage.repeated
    assert stage.update(b.copy(), 3 * DT_S) is None
    # The tracker saw the repeats (its stamp went on), so the next view is one frame on.
    after = stage.update(c, 4 * DT_S)
    assert after is not None
    assert [stage.repeated] == [False]  # (a list: mypy narrowed the property above)
    assert after.dt_s == 4 * DT_S - 3 * DT_S
    assert after.size > 50


def test_a_still_camera_is_tracked_until_it_has_measured() -> None:
    # At the start (nothing measured yet) a repeat goes to the tracker as usual (a field, not
    # None), so the controller starts its cycle from a robot at rest in a noiseless simulation.
    (a,) = frames(1)
    stage = FlowStage()
    stage.update(a, 0.0)
    assert stage.update(a.copy(), DT_S) is not None
    assert not stage.repeated


def test_the_first_view_after_a_black_frame_is_tracked_at_rest() -> None:
    # Black frames give fields with no feature (blind even at rest). The views after one are
    # tracked, repeats or not, until a flow has features again: else a robot standing still
    # after a blackout would never see again.
    a, b = frames(2)
    black = np.zeros_like(a)
    stage = FlowStage()
    stage.update(a, 0.0)
    assert stage.update(b, DT_S) is not None
    dark = stage.update(black, 2 * DT_S)
    assert dark is not None
    assert dark.size == 0
    assert stage.update(black.copy(), 3 * DT_S) is not None  # nothing measured: no repeat
    back = stage.update(b.copy(), 4 * DT_S)
    assert back is not None
    assert back.size == 0  # no track survives the black frame
    assert stage.update(b.copy(), 5 * DT_S) is not None  # the last flow saw nothing
    assert not stage.repeated


def test_a_repeat_across_a_reset_is_still_a_repeat() -> None:
    # Frames skipped in an act phase reset the tracks; a frozen camera delivers the same view
    # after the gap, which must not count as a fresh measurement.
    a, b, c = frames(3)
    stage = FlowStage()
    stage.update(a, 0.0)
    assert stage.update(b, DT_S) is not None
    stage.reset()
    assert stage.update(b.copy(), 5 * DT_S) is None
    assert stage.repeated
    assert stage.update(c, 6 * DT_S) is not None  # a new view: tracked (after the reset)
