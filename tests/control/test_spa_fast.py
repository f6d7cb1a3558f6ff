"""SpaController.needs_frame: which frames a caller may skip without changing a decision."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.config.control import ControllerConfig, ObstacleConfig, SpaConfig
from taunav.control.spa import SpaController
from taunav.types import FlowField, RoiTaus

if TYPE_CHECKING:
    from taunav.control.spa import ControlOutput

HZ = 60.0
CORRIDOR = RoiTaus(far_left=0.75, left=1.5, centre=math.nan, right=0.5, far_right=0.25)
# Centre tau below the obstacle threshold on every other perceive step: obstacle manoeuvres
# (and, with hold_offset, lengthened act phases) interleave with corridor steps.
OBSTACLE = RoiTaus(far_left=2.0, left=3.0, centre=1.5, right=3.2, far_right=2.1)


class RecordingPool:
    """Remembers the stamp of every pooled field; result() is the corridor, or alternates
    corridor and obstacle."""

    def __init__(self, *, obstacles: bool = True) -> None:
        self.obstacles = obstacles
        self.added: list[float] = []
        self._n = 0
        self._calls = 0

    def add(self, field: FlowField) -> None:
        self.added.append(field.stamp_s)
        self._n += 1

    def result(self) -> RoiTaus:
        self._calls += 1
        return OBSTACLE if self.obstacles and self._calls % 2 == 0 else CORRIDOR

    def reset(self) -> None:
        self._n = 0

    @property
    def n_frames(self) -> int:
        return self._n


def flow(stamp_s: float) -> FlowField:
    return FlowField(752, 480, 1.0 / HZ, [], [], [], [], stamp_s=stamp_s)


def decisions(outputs: list[ControlOutput]) -> list[tuple[object, ...]]:
    return [(o.command, o.phase, o.mode, o.perceived, o.stopped, o.obstacle_phase) for o in outputs]


def test_needs_frame_pattern_at_60_hz() -> None:
    # alpha = 0.4 s = 24 frames, beta = 0.25 s = 15 frames. Step 24 perceives and starts the act
    # phase; steps 25..38 act and ignore their flow; step 39 (t = 0.65 s) starts the next sense
    # phase, whose first pooled flow (step 40) is measured from frame 39. So frames 25..38 of
    # each 39-frame cycle are the skippable ones: 14 of 39.
    ctrl = SpaController(ControllerConfig(), accumulator=RecordingPool(obstacles=False))
    needed = []
    for k in range(39 * 3):
        needed.append(ctrl.needs_frame(k / HZ))
        ctrl.step(flow(k / HZ), k / HZ)
    skipped = [k for k, need in enumerate(needed) if not need]
    assert skipped == [k for cycle in range(3) for k in range(39 * cycle + 25, 39 * cycle + 39)]


def test_needs_frame_is_a_pure_query() -> None:
    asked, plain = (SpaController(ControllerConfig(), accumulator=RecordingPool()) for _ in "ab")
    out_asked, out_plain = [], []
    for k in range(100):
        for _ in range(3):
            asked.needs_frame(k / HZ + 0.3)
        out_asked.append(asked.step(flow(k / HZ), k / HZ))
        out_plain.append(plain.step(flow(k / HZ), k / HZ))
    assert decisions(out_asked) == decisions(out_plain)


def test_continuous_mode_and_first_step_always_need_the_frame() -> None:
    continuous = SpaController(
        ControllerConfig(spa=SpaConfig(enabled=False)), accumulator=RecordingPool()
    )
    spa = SpaController(ControllerConfig(), accumulator=RecordingPool())
    assert spa.needs_frame(0.0)  # before the first step
    for k in range(80):
        assert continuous.needs_frame(k / HZ)
        continuous.step(flow(k / HZ), k / HZ)


def test_clock_restart_needs_the_frame() -> None:
    ctrl = SpaController(ControllerConfig(), accumulator=RecordingPool())
    for k in range(30):  # into the first act phase
        ctrl.step(flow(k / HZ), k / HZ)
    assert not ctrl.needs_frame(30 / HZ)
    assert ctrl.needs_frame(-100.0)  # a jump back restarts the controller: a new sense phase


@settings(max_examples=30, deadline=None)
@given(
    alpha_s=st.floats(0.05, 0.6),
    beta_s=st.floats(0.02, 0.5),
    settle_frac=st.floats(0.0, 0.9),
    rate_hz=st.sampled_from([15.0, 30.0, 50.0, 60.0]),
    hold_offset=st.booleans(),
)
def test_skipping_unneeded_frames_changes_no_decision(
    alpha_s: float, beta_s: float, settle_frac: float, rate_hz: float, hold_offset: bool
) -> None:
    # One controller gets every flow field, the other None wherever needs_frame said False:
    # the commands, phases, modes and the fields pooled must be the same.
    spa = SpaConfig(alpha_s=alpha_s, beta_s=beta_s, settle_s=settle_frac * alpha_s)
    config = ControllerConfig(spa=spa, obstacle=ObstacleConfig(hold_offset=hold_offset))
    pools = RecordingPool(), RecordingPool()
    full, skipping = (SpaController(config, accumulator=p) for p in pools)
    out_full, out_skip = [], []
    skipped = 0
    for k in range(int(6.0 * rate_hz)):
        t = k / rate_hz
        field = FlowField(752, 480, 1.0 / rate_hz, [], [], [], [], stamp_s=t)
        need = skipping.needs_frame(t)
        skipped += not need
        out_full.append(full.step(field, t))
        out_skip.append(skipping.step(field if need else None, t))
    assert decisions(out_skip) == decisions(out_full)
    assert pools[0].added == pools[1].added
    if beta_s * rate_hz >= 2.0:
        assert skipped > 0
