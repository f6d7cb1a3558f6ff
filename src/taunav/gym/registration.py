"""Gymnasium ids of taunav's bundled worlds: ``taunav/<world-id>-v0``."""

from __future__ import annotations

from typing import Final

import gymnasium

from taunav.sim.world import bundled_world_ids

__all__ = ["ENTRY_POINT", "NAMESPACE", "VERSION", "env_id", "register_envs"]

#: Namespace of every id (``gymnasium.make("taunav/corridor-v0")``).
NAMESPACE: Final = "taunav"
#: Version suffix of every id; bumped when the observation, action or reward changes.
VERSION: Final = 0
#: Where Gymnasium finds the environment class.
ENTRY_POINT: Final = "taunav.gym.env:TaunavEnv"


def env_id(world_id: str) -> str:
    """The Gymnasium id of a bundled world, e.g. ``"taunav/corridor-v0"``."""
    return f"{NAMESPACE}/{world_id}-v{VERSION}"


def register_envs() -> tuple[str, ...]:
    """Register ``taunav/<world-id>-v0`` for every bundled world; safe to call again.

    An id already in the registry is left as it is (no "overriding" warning), so importing
    `taunav.gym` twice, reloading it or calling this again changes nothing.

    Returns:
        The ids, in the order of `taunav.sim.bundled_world_ids()`.
    """
    ids = []
    for world_id in bundled_world_ids():
        name = env_id(world_id)
        if name not in gymnasium.registry:
            gymnasium.register(
                id=name,
                entry_point=ENTRY_POINT,
                kwargs={"world": world_id},
                nondeterministic=False,
            )
        ids.append(name)
    return tuple(ids)
