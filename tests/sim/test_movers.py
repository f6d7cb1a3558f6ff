"""Moving objects (a world's ``movers``): loader, poses, rendering, collisions, determinism."""

from __future__ import annotations

import copy
import hashlib
import math
from typing import Any

import numpy as np
import pytest

from taunav.errors import ConfigError, WorldError
from taunav.sim.camera import CameraConfig
from taunav.sim.env import NavEnv
from taunav.sim.ground_truth import SurfaceKind
from taunav.sim.movers import LoopMode, Mover, MoverKind, mover_max_shift_m, mover_pose
from taunav.sim.renderer import Renderer
from taunav.sim.robot import RobotConfig
from taunav.sim.world import Pose2D, Texture, TextureKind, World, load_world, world_from_dict
from taunav.sim.world_schema import world_to_dict

_FAR_WALL = {"points": [[-5.0, 20.0], [5.0, 20.0]]}


def _world(movers: list[dict[str, Any]], *, theta_deg: float = 90.0) -> World:
    data = {
        "name": "movers",
        "walls": [_FAR_WALL],
        "start": {"x": 0.0, "y": 0.0, "theta_deg": theta_deg},
        "movers": movers,
    }
    return world_from_dict(data, source="m.yaml")


def _pillar(**changes: Any) -> dict[str, Any]:
    entry: dict[str, Any] = {
        "kind": "pillar",
        "radius_m": 0.25,
        "path": [[-2.0, 3.0], [2.0, 3.0]],
        "speed_mps": 1.0,
    }
    entry.update(changes)
    return {key: value for key, value in entry.items() if value is not None}


# -- loader -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("changes", "field", "words"),
    [
        ({"kind": "cone"}, "movers[0].kind", "expected one of pillar, box"),
        ({"loop": "pingpog"}, "movers[0].loop", "did you mean 'pingpong'"),
        ({"speed_mps": 0.0}, "movers[0].speed_mps", "> 0"),
        ({"speed_mps": "fast"}, "movers[0].speed_mps", "'fast'"),
        ({"start_delay_s": -1.0}, "movers[0].start_delay_s", ">= 0"),
        ({"radius_m": -0.1}, "movers[0].radius_m", "> 0"),
        ({"radius_m": None}, "movers[0].radius_m", "required for kind 'pillar'"),
        ({"size_m": [0.5, 0.5]}, "movers[0].size_m", "not used by kind 'pillar'"),
        ({"path": [[0.0, 3.0]]}, "movers[0].path", "at least 2 points"),
        ({"path": [[0.0, 3.0], [0.0, 3.0]]}, "movers[0].path", "zero length"),
        ({"height_m": 0.0}, "movers[0].height_m", "> 0"),
        ({"speeed": 1.0}, "movers[0].speeed", "did you mean 'speed_mps'"),
        ({"texture": {"kind": "noise", "p": 0.5}}, "movers[0].texture.p", "not used"),
    ],
)
def test_each_bad_field_is_a_world_error_naming_it(
    changes: dict[str, Any], field: str, words: str
) -> None:
    entry = _pillar()
    entry.update(changes)
    entry = {key: value for key, value in entry.items() if value is not None}
    with pytest.raises(WorldError, match=r"^m\.yaml: ") as caught:
        _world([entry])
    assert f"{field}:" in str(caught.value)
    assert words in str(caught.value)


def test_box_needs_size_and_not_radius() -> None:
    with pytest.raises(WorldError, match=r"movers\[0\]\.size_m: required for kind 'box'"):
        _world([_pillar(kind="box", radius_m=None)])
    with pytest.raises(WorldError, match=r"movers\[0\]\.size_m: expected two sizes > 0"):
        _world([_pillar(kind="box", radius_m=None, size_m=[0.5, 0.0])])


def test_the_start_must_be_clear_of_a_movers_whole_path() -> None:
    # The path's nearest point is (0, 0.5), 0.5 m from the start; a 0.25 m pillar sweeps to
    # 0.25 m from it, short of the 0.3 m the start needs.
    with pytest.raises(WorldError, match=r"start: .*0\.25 m from the path of movers\[0\]"):
        _world([_pillar(path=[[-2.0, 0.5], [2.0, 0.5]])])
    # A box's reach is its half-diagonal: 0.6 x 0.8 -> 0.5 m, so a path 0.75 m away is 0.25 m.
    with pytest.raises(WorldError, match=r"movers\[0\]"):
        _world(
            [_pillar(kind="box", radius_m=None, size_m=[0.6, 0.8], path=[[-2, 0.75], [2, 0.75]])]
        )
    # LOOP closes the path: (2, 3) back to (-2, 3) passes nowhere new, but (3, 3) -> (3, -3)
    # back to (-3, -3) ... the closing segment (-3, -3) -> (3, 3) runs through the start.
    path = [[3.0, 3.0], [3.0, -3.0], [-3.0, -3.0]]
    _world([_pillar(path=path)])
    with pytest.raises(WorldError, match=r"movers\[0\]"):
        _world([_pillar(path=path, loop="loop")])
    _world([_pillar(path=[[-2.0, 0.8], [2.0, 0.8]])])  # 0.8 - 0.25 = 0.55 m: clear


def test_world_file_round_trip() -> None:
    world = _world([_pillar(loop="pingpong", start_delay_s=1.5, height_m=1.8)])
    again = world_from_dict(world_to_dict(world), source="again")
    assert again.movers == world.movers
    assert "movers" not in world_to_dict(load_world("corridor"))  # static files as they were


# -- poses ------------------------------------------------------------------------------


def _mover(
    loop: LoopMode, path: tuple[tuple[float, float], ...] = ((0.0, 0.0), (2.0, 0.0))
) -> Mover:
    texture = Texture(TextureKind.UNIFORM)
    return Mover(MoverKind.BOX, path, 0.5, texture, size_m=(0.4, 0.2), start_delay_s=1.0, loop=loop)


def test_mover_pose_pins() -> None:
    once, pingpong = _mover(LoopMode.ONCE), _mover(LoopMode.PINGPONG)
    # Travelled s = 0.5 m/s * (t - 1 s): t = 0.5 -> waiting at path[0]; t = 3 -> s = 1 -> x = 1.
    assert mover_pose(once, 0.5) == Pose2D(0.0, 0.0, 0.0)
    assert mover_pose(once, 3.0) == Pose2D(1.0, 0.0, 0.0)
    # ONCE stays at the end: t = 9 -> s = 4 > 2.
    assert mover_pose(once, 9.0) == Pose2D(2.0, 0.0, 0.0)
    # PINGPONG: t = 6 -> s = 2.5, 0.5 m back from the end -> x = 1.5; it backs, yaw stays 0.
    assert mover_pose(pingpong, 6.0) == Pose2D(1.5, 0.0, 0.0)
    # t = 9.5 -> s = 4.25: one period (4 m) and 0.25 m -> x = 0.25.
    assert mover_pose(pingpong, 9.5) == Pose2D(0.25, 0.0, 0.0)
    # LOOP round the triangle (0,0) -> (2,0) -> (2,2) -> back, 4 + 2 sqrt 2 m: t = 6 -> s =
    # 2.5: 0.5 m up the second side, yaw +90 deg; t = 1 + 2 * (4 + 2 sqrt 2) -> s = one lap.
    loop = _mover(LoopMode.LOOP, ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0)))
    assert mover_pose(loop, 6.0) == Pose2D(2.0, 0.5, math.pi / 2)
    lap = mover_pose(loop, 1.0 + 2.0 * (4.0 + 2.0 * math.sqrt(2.0)))
    assert lap.x_m == pytest.approx(0.0, abs=1e-12)
    assert lap.y_m == pytest.approx(0.0, abs=1e-12)
    # The closing side runs from (2, 2) to (0, 0): yaw -135 deg; t = 1 + 2 * 5 -> s = 5.
    assert mover_pose(loop, 11.0).theta_rad == pytest.approx(-3.0 * math.pi / 4)


def test_shift_bound_includes_the_turn_of_a_box_at_a_vertex() -> None:
    straight = _mover(LoopMode.PINGPONG)
    assert mover_max_shift_m(straight, 0.01) == pytest.approx(0.005)
    turning = _mover(LoopMode.LOOP, ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0)))
    # 0.005 m of travel plus twice the 0.4 x 0.2 box's half-diagonal, hypot(0.2, 0.1).
    assert mover_max_shift_m(turning, 0.01) == pytest.approx(0.005 + 2.0 * math.hypot(0.2, 0.1))


# -- rendering and ground truth ---------------------------------------------------------


def test_a_crossing_pillar_is_seen_where_the_geometry_says() -> None:
    # Camera at the origin heading +y; the pillar crosses along y = 3 at 1 m/s from x = -2.
    # At t = 1.5 s its centre is at x = -0.5, i.e. 0.5 m to the left at 3 m ahead: lateral slope
    # a = 0.5 / 3, column cx - fx a. At t = 2 s it is dead ahead: the centre ray meets it at a
    # depth of 3 - 0.25 = 2.75 m.
    world = _world([_pillar(height_m=1.8)])
    camera = CameraConfig(width_px=188, height_px=120)
    renderer = Renderer(world, camera)
    pose = Pose2D(0.0, 0.0, math.pi / 2)
    centre = renderer.ray_hits(pose, [camera.cx_px], [camera.cy_px], t_s=2.0)
    assert centre.depth_m[0] == pytest.approx(2.75, abs=1e-12)
    mover_id = int(centre.surface_id[0])
    assert renderer.surface_kind(mover_id) == (SurfaceKind.MOVER, 0)
    column = camera.cx_px - camera.fx_px * 0.5 / 3.0
    seen = renderer.ray_hits(pose, [column], [camera.cy_px], t_s=1.5)
    assert seen.surface_id[0] == mover_id
    # That ray runs through the centre, 3 m ahead: it meets the pillar r short of it along the
    # ray, whose length per metre of depth is |c| / 3, |c| = hypot(3, 0.5): t = 3 - 3 r / |c|.
    assert seen.depth_m[0] == pytest.approx(3.0 - 0.75 / math.hypot(3.0, 0.5), abs=1e-9)
    # At t = 0 it is at x = -2, out of the centre ray: the wall 20 m ahead is seen there.
    assert renderer.ray_hits(pose, [camera.cx_px], [camera.cy_px], t_s=0.0).depth_m[0] == 20.0
    # The ground truth of a frame is at its time, and stays there after other renders.
    truth = renderer.ground_truth(pose, t_s=2.0)
    renderer.render(pose, t_s=0.0)
    row, col = round(camera.cy_px), round(camera.cx_px)
    assert truth.surface_id[row, col] == mover_id
    # The frames differ where the pillar moved, and a frame is a function of (pose, t).
    assert not np.array_equal(renderer.render(pose, t_s=0.0), renderer.render(pose, t_s=2.0))
    assert np.array_equal(renderer.render(pose, t_s=2.0), renderer.render(pose, t_s=2.0))


def test_a_static_worlds_frames_are_the_same_bit_for_bit() -> None:
    # sha256 of this frame before movers existed (commit 9989d99), and with t_s given.
    world = load_world("central-obstacle")
    renderer = Renderer(world, CameraConfig(width_px=188, height_px=120))
    pose = Pose2D(0.1, world.start.y_m + 1.0, world.start.theta_rad + 0.1)
    before = "b28722735057848081355362273166652abb0379d684d448bd1a621760e87038"
    for t_s in (None, 0.0, 7.5):
        frame = renderer.render(pose) if t_s is None else renderer.render(pose, t_s=t_s)
        assert hashlib.sha256(frame.tobytes()).hexdigest() == before
    assert renderer.at(7.5) is renderer


# -- collisions -------------------------------------------------------------------------


class _BlankTimedRenderer:
    """A 4x2 gray frame at any pose and time: the physics is under test, not the picture."""

    def render(self, pose: Pose2D, *, t_s: float | None = None) -> np.ndarray[Any, Any]:
        del pose, t_s
        return np.full((2, 4), 128, dtype=np.uint8)

    def ground_truth(self, pose: Pose2D, *, t_s: float | None = None) -> Any:
        raise NotImplementedError((pose, t_s))


class _BlankRenderer:
    def render(self, pose: Pose2D) -> np.ndarray[Any, Any]:
        del pose
        return np.full((2, 4), 128, dtype=np.uint8)

    def ground_truth(self, pose: Pose2D) -> Any:
        raise NotImplementedError(pose)


def _oncoming() -> tuple[World, float]:
    # The robot stands at the origin turned so that its front-left corner points along +y:
    # the corner is at body angle atan2(w/2, l/2), so heading 90 deg minus that puts it at
    # (0, reach), reach = hypot(l/2, w/2). A 0.25 m pillar comes down x = 0 from y = 6 at
    # 0.5 m/s and stops at y = 0.56 (0.56 - 0.25 = 0.31 m from the start point: clear of the
    # 0.3 m the loader needs), so it touches the corner when its centre is at y = reach + 0.25:
    # after (6 - reach - 0.25) / 0.5 seconds.
    robot = RobotConfig()
    half_l, half_w = robot.length_m / 2.0, robot.width_m / 2.0
    theta_deg = 90.0 - math.degrees(math.atan2(half_w, half_l))
    reach = math.hypot(half_l, half_w)
    world = _world([_pillar(path=[[0.0, 6.0], [0.0, 0.56]], speed_mps=0.5)], theta_deg=theta_deg)
    return world, (6.0 - reach - 0.25) / 0.5


def _stand_still(env: NavEnv) -> dict[str, Any]:
    _, info = env.reset(seed=0)
    while not env.done:
        _, _, _, info = env.step((0.0, 0.0), render=False)
    return info


def test_a_robot_standing_still_is_hit_by_a_mover_at_the_time_the_geometry_says() -> None:
    world, hit_s = _oncoming()
    env = NavEnv(
        world, camera=CameraConfig(width_px=4, height_px=2), renderer=_BlankTimedRenderer()
    )
    info = _stand_still(env)
    assert info["collided"]
    assert not info["goal_reached"]
    assert info["min_clearance_m"] == 0.0 or info["min_clearance_m"] <= 1e-9
    # Contact is found at the first physics step ending at or after hit_s (within one step).
    assert info["stamp_s"] - env.frame_period_s < hit_s <= info["stamp_s"]
    # And the clearance is the geometry's: positive one physics step before, 0 one after.
    assert env.clearance_m(info["pose"], t_s=hit_s - env.physics_dt_s) > 0.0
    assert env.clearance_m(info["pose"], t_s=hit_s + env.physics_dt_s) == 0.0
    # Same pose, the pillar standing at path[0]: no collision before the time limit.
    parked = _world([_pillar(path=[[0.0, 6.0], [0.0, 0.56]], start_delay_s=1e4)],
                    theta_deg=world.start.theta_rad * 180 / math.pi)  # fmt: skip
    env = NavEnv(parked, camera=CameraConfig(width_px=4, height_px=2),
                 renderer=_BlankTimedRenderer(), time_limit_s=15.0)  # fmt: skip
    assert not _stand_still(env)["collided"]


def test_the_substep_shortcut_agrees_with_an_exact_check_at_every_step(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # A robot driving up at 0.2 m/s and a pillar crossing 2 m ahead back and forth at 10 m/s,
    # 1 m a frame at 10 Hz: each pass is nearer than the last, and nearest between frames. With the
    # shortcut and with an exact clearance at every physics step (the robot's shift bound made
    # infinite), every frame's clearance and the episode's minimum are the same.
    world = _world([_pillar(path=[[-3.5, 2.0], [3.5, 2.0]], speed_mps=10.0, loop="pingpong")])
    camera = CameraConfig(width_px=4, height_px=2, rate_hz=10.0)

    def run() -> list[tuple[Any, ...]]:
        env = NavEnv(world, camera=camera, physics_hz=100.0, renderer=_BlankTimedRenderer(),
                     time_limit_s=6.0)  # fmt: skip
        _, info = env.reset(seed=0)
        rows = []
        while not env.done:
            _, _, _, info = env.step((0.2, 0.0), render=False)
            rows.append((info["collided"], info["min_clearance_m"],
                         info["episode_min_clearance_m"]))  # fmt: skip
        return rows

    shortcut = run()
    monkeypatch.setattr(NavEnv, "_max_shift_m", lambda self, before, after: math.inf)
    assert run() == shortcut


def test_a_renderer_without_time_is_refused_for_a_world_with_movers() -> None:
    world, _ = _oncoming()
    with pytest.raises(ConfigError, match=r"renderer: world 'movers' has movers"):
        NavEnv(world, renderer=_BlankRenderer())


# -- determinism ------------------------------------------------------------------------


def test_same_seed_same_episode_with_movers() -> None:
    world = _world([_pillar(path=[[-2.0, 2.5], [2.0, 2.5]], speed_mps=0.6, loop="pingpong"),
                    _pillar(kind="box", radius_m=None, size_m=[0.6, 0.4],
                            path=[[2.0, 6.0], [-2.0, 6.0], [-2.0, 9.0]], loop="loop")])  # fmt: skip
    camera = CameraConfig(width_px=64, height_px=40)

    def run() -> tuple[list[Any], str]:
        env = NavEnv(world, camera=camera, time_limit_s=4.0)
        frame, info = env.reset(seed=3)
        digest = hashlib.sha256(frame.tobytes())
        poses = [info["pose"]]
        while not env.done:
            frame, _, _, info = env.step((0.3, 0.1))
            digest.update(frame.tobytes())
            poses.append((info["pose"], info["min_clearance_m"]))
        return poses, digest.hexdigest()

    first = run()
    assert run() == first
    assert copy.deepcopy(world) == world
