"""Where worlds come from: the bundled world files (``taunav/sim/worlds``) and paths to others.

A world is named by a bundled id such as ``"corridor"`` or by a path to a ``.yaml`` world file;
:func:`load_world` reads it with the one YAML reader (:mod:`taunav.yamlio`, duplicate keys
refused) and validates it with :func:`~taunav.sim.world_schema.world_from_dict`.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from taunav.errors import WorldError, did_you_mean
from taunav.sim.world_schema import world_from_dict
from taunav.yamlio import load_yaml_text

if TYPE_CHECKING:
    from collections.abc import Iterable

    from taunav.sim.world_model import World

__all__ = ["bundled_world_ids", "load_world"]


def _worlds_dir() -> Any:
    return resources.files("taunav").joinpath("sim", "worlds")


def bundled_world_ids() -> tuple[str, ...]:
    """Ids of the worlds bundled with taunav (file stems in ``taunav/sim/worlds``), sorted."""
    folder = _worlds_dir()
    if not folder.is_dir():
        return ()
    names: Iterable[str] = (entry.name for entry in folder.iterdir())
    return tuple(sorted(name[: -len(".yaml")] for name in names if name.endswith(".yaml")))


def load_world(world: str | os.PathLike[str]) -> World:
    """Load a world from a bundled id (``"corridor"``) or from a path to a ``.yaml`` file.

    Args:
        world: A bundled id (see :func:`bundled_world_ids`) or a path to any world file.

    Returns:
        The validated world; ``source`` is the file name (bundled) or the path given.

    Raises:
        WorldError: If the world cannot be found or read, is not valid YAML, or fails validation.
    """
    text_path = os.fspath(world)
    ids = bundled_world_ids()
    if isinstance(world, str) and world in ids:
        source = f"{world}.yaml"
        entry = _worlds_dir().joinpath(source)
        with resources.as_file(entry) as file_path:
            return world_from_dict(
                load_yaml_text(
                    file_path.read_text(encoding="utf-8"), source=source, error=WorldError
                ),
                source=source,
                base_dir=file_path.parent,
            )
    path = Path(text_path).expanduser()
    if not path.is_file():
        if isinstance(world, str) and os.sep not in world and not path.suffix:
            hint = did_you_mean(world, ids)
            msg = f"world {world!r}: not a bundled world ({', '.join(ids)}) nor a file{hint}"
        else:
            hint = f"; did you mean the bundled world {path.stem!r}?" if path.stem in ids else ""
            msg = f"{text_path}: no such world file{hint}"
        raise WorldError(msg)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        msg = f"{text_path}: cannot read the world file ({exc})"
        raise WorldError(msg) from None
    data = load_yaml_text(text, source=text_path, error=WorldError)
    if data is None:
        msg = f"{text_path}: the file is empty; expected a world mapping"
        raise WorldError(msg)
    return world_from_dict(data, source=text_path, base_dir=path.resolve().parent)
