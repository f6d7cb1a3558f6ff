"""Gymnasium environments over taunav's simulator, and the tau controller as a policy.

Importing this package registers ``taunav/<world-id>-v0`` for every bundled world (see
`taunav.sim.bundled_world_ids`; registering again is a no-op)::

    import gymnasium
    import taunav.gym

    env = gymnasium.make(
        "taunav/corridor-v0", config={"camera.width_px": 188, "camera.height_px": 120}
    )
    policy = taunav.gym.TauPolicy(config=env.unwrapped.config)
    obs, info = env.reset(seed=0)
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))

Needs the ``gym`` extra (``pip install -e '.[gym]'``). See docs/gym.md for the spaces, the
reward, termination and rendering.
"""

from __future__ import annotations

from taunav.gym.env import ObservationMode, RenderMode, RewardConfig, TaunavEnv
from taunav.gym.policy import TauPolicy, observation_image
from taunav.gym.progress import ProgressCoordinate, ProgressReference
from taunav.gym.registration import NAMESPACE, env_id, register_envs

__all__ = [
    "NAMESPACE",
    "ObservationMode",
    "ProgressCoordinate",
    "ProgressReference",
    "RenderMode",
    "RewardConfig",
    "TauPolicy",
    "TaunavEnv",
    "env_id",
    "observation_image",
    "register_envs",
]

register_envs()
