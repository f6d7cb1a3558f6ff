from __future__ import annotations

import dataclasses
import importlib
import math
import pickle
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import taunav.gym
from taunav.errors import ConfigError, InputError
from taunav.gym import ObservationMode, ProgressReference, RewardConfig, TaunavEnv, env_id
from taunav.sim import bundled_world_ids, load_world
from taunav.sim.world import StartNoise
from tests.gym.settings import SMALL

#: check_env's advice for Box actions not in [-1, 1]: ours are in physical units on purpose.
NORMALISED_ACTION_ADVICE = "we recommend using a symmetric and normalized space"


def small(**extra: object) -> dict[str, object]:
    return {**SMALL, **extra}


# -- registration ---------------------------------------------------------------------------


def test_every_bundled_world_is_registered() -> None:
    ids = {f"taunav/{world}-v0" for world in bundled_world_ids()}
    assert len(ids) == 15
    assert "taunav/loop-v0" in ids  # the soak ring, a world without a goal, too
    assert ids <= set(gymnasium.registry)
    assert set(taunav.gym.register_envs()) == ids
    spec = gymnasium.spec("taunav/corridor-v0")
    assert spec.kwargs == {"world": "corridor"}
    assert spec.nondeterministic is False


def test_registering_again_neither_warns_nor_fails() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        taunav.gym.register_envs()
        importlib.reload(taunav.gym)
        importlib.import_module("taunav.gym")


# -- Gymnasium's checker ----------------------------------------------------------------------


@pytest.mark.parametrize("world", ["corridor", "l-turn"])
@pytest.mark.parametrize("observation", list(ObservationMode))
def test_check_env_passes(world: str, observation: ObservationMode) -> None:
    env = gymnasium.make(
        env_id(world), config=SMALL, observation=observation, render_mode="rgb_array"
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=False)
    messages = [str(w.message) for w in caught]
    assert all(NORMALISED_ACTION_ADVICE in m for m in messages), messages
    env.close()


def test_spaces_follow_camera_and_robot() -> None:
    env = TaunavEnv(
        world="corridor",
        config=small(**{"robot.max_speed_mps": 1.5, "robot.max_yaw_rate_radps": 2.0}),
        observation=ObservationMode.IMAGE_IMU,
    )
    image = env.observation_space["image"]
    assert image.shape == (120, 188, 1)
    assert image.dtype == np.uint8
    imu = env.observation_space["imu"]
    np.testing.assert_array_equal(imu.high, np.array([2.0, 1.5], dtype=np.float32))
    assert env.action_space.dtype == np.float32
    np.testing.assert_array_equal(env.action_space.low, [-1.5, -2.0])
    np.testing.assert_array_equal(env.action_space.high, [1.5, 2.0])
    obs, _ = env.reset(seed=0)
    assert obs["image"].shape == (120, 188, 1)
    obs, *_ = env.step(np.array([1.0, 0.5], dtype=np.float32))
    np.testing.assert_array_equal(
        obs["imu"],
        np.array([env.nav.state.yaw_rate_radps, env.nav.state.speed_mps], dtype=np.float32),
    )


# -- determinism ------------------------------------------------------------------------------


def _rollout(env: gymnasium.Env, actions: list[np.ndarray]) -> tuple[list, list]:
    obs, _ = env.reset(seed=3)
    frames, rewards = [obs], []
    for action in actions:
        obs, reward, terminated, truncated, _ = env.step(action)
        frames.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return frames, rewards


@pytest.mark.parametrize("world", bundled_world_ids())
def test_same_seed_same_episode(world: str) -> None:
    env = gymnasium.make(env_id(world), config=SMALL)
    env.action_space.seed(7)
    actions = [env.action_space.sample() for _ in range(20)]
    frames_a, rewards_a = _rollout(env, actions)
    frames_b, rewards_b = _rollout(env, actions)
    assert len(frames_a) == len(frames_b) > 1
    for a, b in zip(frames_a, frames_b, strict=True):
        np.testing.assert_array_equal(a, b)
    assert rewards_a == rewards_b
    env.close()


def test_seeded_first_reset_fixes_the_whole_sequence() -> None:
    def seeds() -> list[int | None]:
        env = TaunavEnv(world="lab-corridor", config=SMALL)
        env.reset(seed=11)
        out = [env.episode_seed]
        for _ in range(3):
            env.reset()
            out.append(env.episode_seed)
        return out

    first, second = seeds(), seeds()
    assert first == second
    assert first[0] == 11
    assert len(set(first)) == 4


def test_seeded_reset_is_the_navenv_episode() -> None:
    env = TaunavEnv(world="corridor", config=SMALL)
    obs, info = env.reset(seed=5)
    nav = taunav.sim.make(
        "corridor", camera=env.config.camera, robot=env.config.robot, physics_hz=100.0
    )
    frame, nav_info = nav.reset(seed=5)
    np.testing.assert_array_equal(obs[:, :, 0], frame)
    assert info["pose"] == nav_info["pose"]


# -- reward -----------------------------------------------------------------------------------


def _straight_corridor(**config: object) -> TaunavEnv:
    # Corridor without start noise: the robot starts on the centreline, heading along it.
    world = dataclasses.replace(load_world("corridor"), start_noise=StartNoise())
    return TaunavEnv(world=world, config=small(**config))


def test_pin_progress_reward_on_a_straight_centreline() -> None:
    # Camera 60 Hz, physics 100 Hz: a frame is n = ceil(100 / 60) = 2 physics steps of
    # dt = 1/120 s. From rest with max_accel 20 m/s^2 the applied speed is a*dt = 1/6 m/s in
    # the first step and 2*a*dt = 1/3 m/s in the second, so frame 1 covers (1/6 + 1/3) / 120
    # = 1/240 m. Frame 2 reaches v = 0.5 m/s in its first step (1/3 + 1/6) and holds it:
    # v * (1/60 s) = 1/120 m. The robot moves straight along the centreline (heading exactly
    # along it, no yaw), so the progress reward equals the distance travelled.
    env = _straight_corridor()
    env.reset(seed=0)
    speed_mps = 0.5
    _, reward_1, *_ = env.step(np.array([speed_mps, 0.0], dtype=np.float32))
    _, reward_2, *_ = env.step(np.array([speed_mps, 0.0], dtype=np.float32))
    assert reward_1 == pytest.approx(1.0 / 240.0, abs=1e-12)
    assert reward_2 == pytest.approx(speed_mps / 60.0, abs=1e-12)
    assert env.progress_reference is ProgressReference.CENTRELINE


def test_pin_time_penalty_and_instant_acceleration() -> None:
    # With a = 1e6 m/s^2 the first physics step already reaches v: progress v * dt exactly;
    # the time penalty takes 0.6 per second, i.e. 0.6 / 60 per frame.
    world = dataclasses.replace(load_world("corridor"), start_noise=StartNoise())
    env = TaunavEnv(
        world=world,
        config=small(**{"robot.max_accel_mps2": 1e6}),
        reward=RewardConfig(time_penalty_per_s=0.6),
    )
    env.reset(seed=0)
    _, reward, _, _, info = env.step([1.0, 0.0])
    assert info["progress_m"] == pytest.approx(1.0 / 60.0, abs=1e-12)
    assert reward == pytest.approx(1.0 / 60.0 - 0.6 / 60.0, abs=1e-12)


def test_without_centreline_progress_is_the_decrease_of_the_goal_distance() -> None:
    world = dataclasses.replace(load_world("corridor"), start_noise=StartNoise(), centreline=None)
    env = TaunavEnv(world=world, config=SMALL)
    assert env.progress_reference is ProgressReference.GOAL
    _, info0 = env.reset(seed=0)
    _, reward, _, _, info1 = env.step([0.5, 0.0])
    goal = world.goal
    assert goal is not None
    before = math.hypot(info0["x_m"] - goal.x_m, info0["y_m"] - goal.y_m)
    after = math.hypot(info1["x_m"] - goal.x_m, info1["y_m"] - goal.y_m)
    assert reward == pytest.approx(before - after, abs=1e-12)
    assert reward == pytest.approx(1.0 / 240.0, abs=1e-12)  # the goal is straight ahead


def test_collision_penalty_and_terminated() -> None:
    env = TaunavEnv(world="corridor", config=SMALL)
    env.reset(seed=0)
    # Turn left on the spot for ~0.4 s (a quarter turn), then drive into the wall at x = -1.85.
    for _ in range(24):
        _, _, terminated, _, _ = env.step([0.0, 4.0])
        assert not terminated
    for _ in range(600):
        _, reward, terminated, truncated, info = env.step([2.0, 0.0])
        if terminated:
            break
    assert terminated
    assert not truncated
    assert info["collided"]
    assert not info["goal_reached"]
    assert reward == info["progress_m"] - 10.0
    with pytest.raises(InputError, match="ended"):
        env.step([0.0, 0.0])
    env.reset(seed=1)  # a new episode after the collision


def test_truncated_on_the_time_limit() -> None:
    # 0.05 s at 60 Hz: ceil(3) = 3 frames.
    env = gymnasium.make(env_id("corridor"), config=small(**{"sim.time_limit_s": 0.05}))
    env.reset(seed=0)
    flags = [env.step(np.zeros(2, dtype=np.float32))[2:4] for _ in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]


def test_goal_bonus_is_configurable_by_mapping() -> None:
    env = TaunavEnv(world="corridor", config=SMALL, reward={"goal_bonus": 3.0})
    assert env.reward_config == RewardConfig(goal_bonus=3.0)
    with pytest.raises(ConfigError, match=r"reward\.goal_bonuss"):
        TaunavEnv(world="corridor", config=SMALL, reward={"goal_bonuss": 3.0})
    with pytest.raises(ConfigError, match="collision_penalty"):
        RewardConfig(collision_penalty=-1.0)


# -- actions ----------------------------------------------------------------------------------


def test_actions_are_clipped_to_the_space() -> None:
    env = TaunavEnv(world="corridor", config=SMALL)
    env.reset(seed=0)
    *_, info = env.step([5.0, -9.0])
    assert info["action_clipped"]
    assert info["command"].speed_mps == 2.0
    assert info["command"].yaw_rate_radps == -4.0
    *_, info = env.step(np.array([0.5, 0.1], dtype=np.float32))
    assert not info["action_clipped"]


@pytest.mark.parametrize("bad", [[math.nan, 0.0], [0.5, math.inf], [1.0], "fast"])
def test_bad_actions_raise_and_simulate_nothing(bad: object) -> None:
    env = TaunavEnv(world="corridor", config=SMALL)
    env.reset(seed=0)
    state = env.nav.state
    with pytest.raises(InputError, match="action"):
        env.step(bad)
    assert env.nav.state == state
    obs, *_ = env.step([0.5, 0.0])  # the episode goes on
    assert obs.dtype == np.uint8


# -- info, render, options --------------------------------------------------------------------


def test_info_is_picklable_and_ground_truth_is_on_the_env() -> None:
    env = TaunavEnv(world="corridor", config=SMALL)
    _, info = env.reset(seed=0)
    _, _, _, _, info = env.step([0.5, 0.0])
    assert "ground_truth" not in info
    assert not any(callable(value) for value in info.values())
    restored = pickle.loads(pickle.dumps(info))
    assert restored["pose"] == info["pose"]
    assert {"progress_m", "progress_coordinate_m", "episode_seed", "stamp_s"} <= set(info)
    truth = env.ground_truth()
    assert truth.depth_m.shape == (120, 188)


def test_render_is_the_camera_view_with_an_inset() -> None:
    env = TaunavEnv(world="corridor", config=SMALL, render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    rgb = env.render()
    assert rgb is not None
    assert rgb.shape == (120, 188, 3)
    assert rgb.dtype == np.uint8
    side = taunav.gym.render.inset_side_px(188, 120)
    camera = np.repeat(obs, 3, axis=2)
    np.testing.assert_array_equal(rgb[side:], camera[side:])
    assert not np.array_equal(rgb[:side, -side:], camera[:side, -side:])

    plain = TaunavEnv(world="corridor", config=SMALL, render_mode="rgb_array", render_inset=False)
    obs, _ = plain.reset(seed=0)
    np.testing.assert_array_equal(plain.render(), np.repeat(obs, 3, axis=2))
    assert TaunavEnv(world="corridor", config=SMALL).render() is None
    assert env.metadata["render_fps"] == 60.0


def test_reset_refuses_options_it_does_not_know() -> None:
    env = TaunavEnv(world="corridor", config=SMALL)
    env.reset(seed=0, options={})
    with pytest.raises(InputError, match="options"):
        env.reset(seed=0, options={"start": 1})


def test_config_errors_name_the_field() -> None:
    with pytest.raises(ConfigError, match=r"camera\.widht_px"):
        TaunavEnv(world="corridor", config={"camera.widht_px": 10})
    with pytest.raises(ConfigError, match="observation"):
        TaunavEnv(world="corridor", config=SMALL, observation="pixels")
    with pytest.raises(ConfigError, match="render_mode"):
        TaunavEnv(world="corridor", config=SMALL, render_mode="human")
    with pytest.raises(ConfigError, match="config"):
        TaunavEnv(world="corridor", config=42)


# -- vector environments ----------------------------------------------------------------------


def _tiny_env(world: str) -> gymnasium.Env:
    # 0.05 s time limit: every episode is 3 frames, so autoreset shows within a few steps.
    return gymnasium.make(env_id(world), config=small(**{"sim.time_limit_s": 0.05}))


def _check_vector_env(envs: gymnasium.vector.VectorEnv) -> None:
    obs, infos = envs.reset(seed=1)
    assert obs.shape == (2, 120, 188, 1)
    assert obs.dtype == np.uint8
    envs.action_space.seed(0)
    truncations = []
    for _ in range(5):
        obs, rewards, _, truncated, infos = envs.step(envs.action_space.sample())
        assert obs.shape == (2, 120, 188, 1)
        assert np.all(np.isfinite(rewards))
        truncations.append(truncated.tolist())
    # Step 3 truncates both; step 4 is the autoreset (frame 0 again), step 5 its first frame.
    assert truncations[2] == [True, True]
    assert truncations[3] == [False, False]
    assert infos["frame_index"].tolist() == [1, 1]
    envs.close()


def test_sync_vector_env_steps_and_autoresets() -> None:
    envs = gymnasium.vector.SyncVectorEnv(
        [lambda: _tiny_env("corridor"), lambda: _tiny_env("l-turn")]
    )
    _check_vector_env(envs)


def test_async_vector_env_steps_and_autoresets() -> None:
    envs = gymnasium.vector.AsyncVectorEnv(
        [lambda: _tiny_env("corridor"), lambda: _tiny_env("lab-turn")]
    )
    _check_vector_env(envs)
