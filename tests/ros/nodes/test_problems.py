"""Throttled problem logging (taunav.ros.nodes.common._Problems) and the resumed-stream rule."""

from __future__ import annotations

import pytest

from taunav.ros.core import (
    CombinedCore,
    CombinedOutput,
    ImageData,
    OpticalFlowCore,
    OpticalFlowData,
)
from taunav.ros.nodes.common import _Problem, _Problems

from .support import Log, image, shifted, texture


class Clock:
    """A wall clock the test moves by hand."""

    def __init__(self) -> None:
        self.now_s = 0.0

    def __call__(self) -> float:
        return self.now_s


def test_a_burst_is_logged_once_with_its_count_at_recovery() -> None:
    log, clock = Log(), Clock()
    problems = _Problems(log, period_s=5.0, clock=clock)
    for _ in range(5):
        problems.report(_Problem.IMAGE, "bad image")
    problems.recovered()
    assert len(log) == 2
    assert log[0].startswith("bad image (further image problems are counted")
    assert log[1] == "image: 4 more message(s) were ignored before recovery"


def test_alternating_good_and_bad_messages_log_once_per_period() -> None:
    # A flaky camera: every other frame is bad (k even), 30 Hz, for 12 s (360 frames, 180 bad).
    # With a 5 s period: the bad frame k = 0 (t = 0) is logged; the bursts after it within 5 s
    # are counted; the bad frame k = 150 (t = 5.0 s) is due and logged with the 74 counted
    # since (k = 2, 4, ..., 148), and k = 300 (t = 10 s) likewise. Three lines, never more.
    log, clock = Log(), Clock()
    problems = _Problems(log, period_s=5.0, clock=clock)
    for k in range(360):
        clock.now_s = k / 30.0
        if k % 2 == 0:
            problems.report(_Problem.IMAGE, "bad image")
        else:
            problems.recovered()
    assert len(log) == 3
    assert log[0] == "bad image (further image problems are counted until the stream recovers)"
    for line in log[1:]:
        assert line == (
            "bad image (further image problems are counted until the stream recovers; "
            "74 more since the last report)"
        )


def test_kinds_are_throttled_apart() -> None:
    log, clock = Log(), Clock()
    problems = _Problems(log, period_s=5.0, clock=clock)
    problems.report(_Problem.IMAGE, "bad image")
    problems.report(_Problem.STAMP, "old stamp")
    assert len(log) == 2  # another kind is not hidden by the first
    problems.recovered()
    problems.report(_Problem.IMAGE, "bad image")  # within the period: counted
    assert len(log) == 2
    clock.now_s = 6.0
    problems.recovered()  # the period passed: the count is reported
    assert log[-1] == "image: 1 more message(s) were ignored before recovery"
    clock.now_s = 11.0
    problems.report(_Problem.IMAGE, "bad image again")
    assert log[-1].startswith("bad image again")


def test_size_changes_at_every_frame_do_not_flood_the_log() -> None:
    # A camera that alternates two sizes at 30 Hz: the size changes at every frame; one line.
    log = Log()
    core = OpticalFlowCore(log=log)
    scene = texture(200, 300)
    for k in range(30):
        size = (120, 188) if k % 2 == 0 else (100, 150)
        assert (
            core.on_image(image(shifted(scene, k % 10, height=size[0], width=size[1]), k)) is None
        )
    assert len(log) == 1
    assert "size changed" in log[0]


def _flow(out: OpticalFlowData | CombinedOutput | None) -> OpticalFlowData | None:
    return out.flow if isinstance(out, CombinedOutput) else out


@pytest.mark.parametrize("make", [OpticalFlowCore, CombinedCore])
def test_a_stream_that_resumes_after_a_silence_starts_new_tracks(
    make: type[OpticalFlowCore | CombinedCore],
) -> None:
    # safety.lost_timeout_s = 1.5 s: frame 1 comes 2 s after frame 0 (the driver died and came
    # back), so it is not tracked from frame 0 (no flow), and frame 2 is tracked from frame 1.
    log = Log()
    core = make(log=log)
    scene = texture()
    core.on_image(image(shifted(scene, 0), 0))
    assert _flow(core.on_image(image(shifted(scene, 1), 60))) is None  # 60 frames = 2 s later
    assert any("2.00 s after the previous one" in line for line in log), log
    flow = _flow(core.on_image(image(shifted(scene, 2), 61)))
    assert flow is not None
    assert abs(flow.dt - 1 / 30) < 1e-9  # tracked from the frame after the gap, not across it
    # 1.5 s exactly is not a gap: tracked across.
    core.reset()
    core.on_image(image(shifted(scene, 0), 100))
    assert _flow(core.on_image(image(shifted(scene, 1), 145))) is not None


def test_bad_image_type_is_typed_problem() -> None:
    log = Log()
    core = OpticalFlowCore(log=log)
    core.on_image(ImageData(1.0, 120, 188, "yuv422", 376, bytes(10)))
    assert log[0].startswith("optical_flow: image dropped")
    assert "further image problems" in log[0]
