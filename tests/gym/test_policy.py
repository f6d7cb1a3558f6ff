from __future__ import annotations

import gymnasium
import numpy as np
import pytest

from taunav.control.spa import Phase
from taunav.errors import InputError
from taunav.experiments.episode import run_config, run_episode
from taunav.gym import ObservationMode, TauPolicy, env_id
from tests.gym.settings import SMALL


def test_tau_policy_reaches_the_corridor_goal() -> None:
    env = gymnasium.make(env_id("corridor"), config=SMALL, observation=ObservationMode.IMAGE_IMU)
    policy = TauPolicy(config=env.unwrapped.config)
    obs, info = env.reset(seed=0)
    perceived = 0
    total = 0.0
    while True:
        action = policy(obs, info)
        assert action in env.action_space
        output = policy.last_output
        assert output is not None
        if output.perceived:
            perceived += 1
            assert policy.last_perceived_taus is output.roi_taus
        obs, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        if terminated or truncated:
            break
    assert info["goal_reached"]
    assert not info["collided"]
    assert not truncated
    assert 20.0 < info["stamp_s"] < 40.0
    assert float(reward) - info["progress_m"] == 10.0  # the goal bonus on the last step
    assert perceived > 20
    taus = policy.last_perceived_taus
    assert taus is not None
    assert np.isfinite(taus.as_array()).any()
    # The whole episode's progress is about the centreline from the start to the goal disc.
    assert total - 10.0 == pytest.approx(info["progress_coordinate_m"], abs=1e-9)
    assert 12.0 < total - 10.0 < 15.0
    # The same pipeline as run_episode: the same run but for the float32 rounding of the
    # actions (Gymnasium's action dtype), which moves the arrival by at most a few frames.
    reference = run_episode("corridor", seed=0, config=run_config(SMALL), plots=False)
    assert reference.success
    assert abs(reference.time_s - info["stamp_s"]) < 0.2


def test_tau_policy_starts_afresh_on_a_reset_frame() -> None:
    env = gymnasium.make(env_id("lab-corridor"), config=SMALL)
    policy = TauPolicy(config=SMALL)
    obs, info = env.reset(seed=1)
    first = [policy(obs, info)]
    for _ in range(30):
        obs, _, _, _, info = env.step(first[-1])
        first.append(policy(obs, info))
    obs, info = env.reset(seed=1)  # no policy.reset(): frame_index 0 resets it
    second = [policy(obs, info)]
    for _ in range(30):
        obs, _, _, _, info = env.step(second[-1])
        second.append(policy(obs, info))
    np.testing.assert_array_equal(np.array(first), np.array(second))
    output = policy.last_output
    assert output is not None
    assert output.phase in (Phase.SENSE, Phase.ACT)


def test_tau_policy_needs_a_stamp_and_an_image() -> None:
    policy = TauPolicy(config=SMALL)
    with pytest.raises(InputError, match="stamp_s"):
        policy(np.zeros((120, 188, 1), dtype=np.uint8), {})
    with pytest.raises(InputError, match="observation"):
        policy(np.zeros((120, 188, 3), dtype=np.float32), {"stamp_s": 0.0})
