"""The world-file format (DESIGN.md section 4): a parsed mapping to a :class:`World` and back.

:func:`world_from_dict` validates everything and raises :class:`~taunav.errors.WorldError`
naming the file and the field, e.g.
``corridor.yaml: walls[1].texture.p: expected a number in [0, 1], got 1.5``.
:func:`world_to_dict` writes the same format.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

from taunav.errors import WorldError, did_you_mean
from taunav.sim.world_model import (
    _DEFAULT_BOX_HEIGHT_M,
    _DEFAULT_CEILING_HEIGHT_M,
    _DEFAULT_WALL_HEIGHT_M,
    Box,
    Goal,
    LoopMode,
    Mover,
    MoverKind,
    Pillar,
    StartNoise,
    Surface,
    Texture,
    TextureKind,
    Wall,
    World,
    _check_number,
    _FieldError,
    _got,
)
from taunav.types import Pose2D

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

__all__ = ["world_from_dict", "world_to_dict"]

_TOP_KEYS: Final = (
    "name", "description", "walls", "pillars", "boxes", "floor", "ceiling", "start",
    "start_noise", "goal", "centreline", "time_limit_s", "movers",
)  # fmt: skip
_MOVER_KEYS: Final = (
    "kind", "radius_m", "size_m", "height_m", "texture", "path", "speed_mps", "start_delay_s",
    "loop",
)  # fmt: skip
_TEXTURE_KEYS: Final = {
    TextureKind.BERNOULLI: ("kind", "p", "cell_m", "seed"),
    TextureKind.UNIFORM: ("kind", "gray"),
    TextureKind.CHECKER: ("kind", "cell_m"),
    TextureKind.NOISE: ("kind", "scale_m", "seed"),
    TextureKind.IMAGE: ("kind", "path", "width_m"),
}


class _Reader:
    """Walks the parsed YAML with the file name and the field path for every error."""

    def __init__(self, source: str, base_dir: Path | None) -> None:
        self.source = source
        self.base_dir = base_dir

    def fail(self, path: str, detail: str) -> WorldError:
        where = f"{self.source}: {path}" if path else self.source
        return WorldError(f"{where}: {detail}")

    def mapping(
        self, path: str, value: object, allowed: Sequence[str], required: Sequence[str] = ()
    ) -> Mapping[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(path, f"expected a mapping, got {_got(value)}")
        for key in value:
            if not isinstance(key, str) or key not in allowed:
                hint = did_you_mean(key, allowed) or f"; expected one of {', '.join(allowed)}"
                raise self.fail(f"{path}.{key}" if path else str(key), f"unknown key{hint}")
        for key in required:
            if key not in value:
                raise self.fail(f"{path}.{key}" if path else key, "missing required field")
        return value

    def sequence(self, path: str, value: object) -> list[Any]:
        if not isinstance(value, list):
            raise self.fail(path, f"expected a list, got {_got(value)}")
        return value

    def build(self, where: str, factory: Any, /, **kwargs: Any) -> Any:
        """Call a dataclass, turning its field errors into errors naming the file and field."""
        try:
            return factory(**kwargs)
        except _FieldError as exc:
            raise self.fail(f"{where}.{exc.name}" if where else exc.name, exc.detail) from None

    def number(self, path: str, value: object, **limits: Any) -> float:
        try:
            return _check_number("", "", value, **limits)
        except _FieldError as exc:
            raise self.fail(path, exc.detail) from None

    def texture(self, path: str, value: object) -> Texture:
        if value is None:
            return Texture(TextureKind.BERNOULLI)
        all_keys = sorted({key for keys in _TEXTURE_KEYS.values() for key in keys})
        data = self.mapping(path, value, all_keys, required=("kind",))
        kinds = [kind.value for kind in TextureKind]
        kind_name = data["kind"]
        if kind_name not in kinds:
            hint = did_you_mean(kind_name, kinds)
            detail = f"expected one of {', '.join(kinds)}, got {_got(kind_name)}{hint}"
            raise self.fail(f"{path}.kind", detail)
        kind = TextureKind(kind_name)
        for key in data:
            if key not in _TEXTURE_KEYS[kind]:
                users = [k.value for k, keys in _TEXTURE_KEYS.items() if key in keys]
                detail = f"not used by kind {kind.value!r} (used by {', '.join(users)})"
                raise self.fail(f"{path}.{key}", detail)
        kwargs = {key: data[key] for key in data if key != "kind"}
        if kind is TextureKind.IMAGE:
            kwargs["path"] = self.image_path(f"{path}.path", data.get("path"))
        return self.build(path, Texture, kind=kind, **kwargs)  # type: ignore[no-any-return]

    def image_path(self, path: str, value: object) -> str:
        if not isinstance(value, str) or not value:
            raise self.fail(path, f"expected a path to a PNG file, got {_got(value)}")
        resolved = Path(value).expanduser()
        if not resolved.is_absolute():
            resolved = (self.base_dir or Path.cwd()) / resolved
        if not resolved.is_file():
            raise self.fail(path, f"no such image file {str(resolved)!r}")
        return str(resolved)


def _read_walls(reader: _Reader, data: object) -> tuple[Wall, ...]:
    walls = []
    for index, item in enumerate(reader.sequence("walls", data)):
        path = f"walls[{index}]"
        entry = reader.mapping(path, item, ("points", "height_m", "texture"), ("points",))
        texture = reader.texture(f"{path}.texture", entry.get("texture"))
        height = entry.get("height_m", _DEFAULT_WALL_HEIGHT_M)
        walls.append(
            reader.build(path, Wall, points=entry["points"], texture=texture, height_m=height)
        )
    return tuple(walls)


def _read_pillars(reader: _Reader, data: object) -> tuple[Pillar, ...]:
    pillars = []
    keys = ("center", "radius_m", "height_m", "texture")
    for index, item in enumerate(reader.sequence("pillars", data)):
        path = f"pillars[{index}]"
        entry = reader.mapping(path, item, keys, ("center", "radius_m"))
        texture = reader.texture(f"{path}.texture", entry.get("texture"))
        pillars.append(
            reader.build(
                path,
                Pillar,
                center=entry["center"],
                radius_m=entry["radius_m"],
                texture=texture,
                height_m=entry.get("height_m", _DEFAULT_WALL_HEIGHT_M),
            )
        )
    return tuple(pillars)


def _read_boxes(reader: _Reader, data: object) -> tuple[Box, ...]:
    boxes = []
    keys = ("center", "size_m", "yaw_deg", "height_m", "texture")
    for index, item in enumerate(reader.sequence("boxes", data)):
        path = f"boxes[{index}]"
        entry = reader.mapping(path, item, keys, ("center", "size_m"))
        texture = reader.texture(f"{path}.texture", entry.get("texture"))
        yaw_deg = reader.number(f"{path}.yaw_deg", entry.get("yaw_deg", 0.0))
        boxes.append(
            reader.build(
                path,
                Box,
                center=entry["center"],
                size_m=entry["size_m"],
                texture=texture,
                yaw_rad=math.radians(yaw_deg),
                height_m=entry.get("height_m", _DEFAULT_BOX_HEIGHT_M),
            )
        )
    return tuple(boxes)


def _read_choice(reader: _Reader, path: str, value: object, enum: type[Any]) -> Any:
    names = [member.value for member in enum]
    if value not in names:
        hint = did_you_mean(str(value), names)
        raise reader.fail(path, f"expected one of {', '.join(names)}, got {_got(value)}{hint}")
    return enum(value)


def _read_movers(reader: _Reader, data: object) -> tuple[Mover, ...]:
    movers = []
    for index, item in enumerate(reader.sequence("movers", data)):
        path = f"movers[{index}]"
        entry = reader.mapping(path, item, _MOVER_KEYS, ("kind", "path", "speed_mps"))
        kind = _read_choice(reader, f"{path}.kind", entry["kind"], MoverKind)
        loop = _read_choice(reader, f"{path}.loop", entry.get("loop", "once"), LoopMode)
        texture = reader.texture(f"{path}.texture", entry.get("texture"))
        movers.append(
            reader.build(
                path,
                Mover,
                kind=kind,
                path=entry["path"],
                speed_mps=entry["speed_mps"],
                texture=texture,
                radius_m=entry.get("radius_m"),
                size_m=entry.get("size_m"),
                height_m=entry.get("height_m"),
                start_delay_s=entry.get("start_delay_s", 0.0),
                loop=loop,
            )
        )
    return tuple(movers)


def _read_surface(reader: _Reader, path: str, data: object, *, ceiling: bool) -> Surface | None:
    if data is None:
        return None
    keys = ("texture", "height_m") if ceiling else ("texture",)
    entry = reader.mapping(path, data, keys)
    texture = reader.texture(f"{path}.texture", entry.get("texture", {"kind": "uniform"}))
    height = entry.get("height_m", _DEFAULT_CEILING_HEIGHT_M) if ceiling else 0.0
    if ceiling:
        height = reader.number(f"{path}.height_m", height, low=0.0, low_open=True)
    return reader.build(path, Surface, texture=texture, height_m=height)  # type: ignore[no-any-return]


def world_from_dict(
    data: Mapping[str, Any], *, source: str = "<dict>", base_dir: Path | None = None
) -> World:
    """Build and validate a world from a mapping shaped like a world file (DESIGN.md section 4).

    Args:
        data: The parsed world file.
        source: Name used in error messages (the file name).
        base_dir: Directory that relative image texture paths are resolved against (the world
            file's folder); None means the current directory.

    Returns:
        The world, with degrees converted to radians and image paths made absolute.

    Raises:
        WorldError: On any unknown key (with a "did you mean"), missing or malformed field,
            degenerate geometry or a start pose inside or too close to a surface.
    """
    reader = _Reader(source, base_dir)
    top = reader.mapping("", data, _TOP_KEYS, ("name", "start"))
    name = top["name"]
    if not isinstance(name, str) or not name.strip():
        raise reader.fail("name", f"expected a non-empty string, got {_got(name)}")
    description = top.get("description", "")
    if description is None:
        description = ""
    if not isinstance(description, str):
        raise reader.fail("description", f"expected a string, got {_got(description)}")
    walls = _read_walls(reader, top.get("walls") or [])
    pillars = _read_pillars(reader, top.get("pillars") or [])
    boxes = _read_boxes(reader, top.get("boxes") or [])
    movers = _read_movers(reader, top.get("movers") or [])
    if not (walls or pillars or boxes or movers):
        detail = "expected at least one surface in walls, pillars, boxes or movers"
        raise reader.fail("walls", detail)
    floor = _read_surface(reader, "floor", top.get("floor"), ceiling=False)
    ceiling = _read_surface(reader, "ceiling", top.get("ceiling"), ceiling=True)
    start_data = reader.mapping("start", top["start"], ("x", "y", "theta_deg"), ("x", "y"))
    start = reader.build(
        "start",
        Pose2D,
        x_m=reader.number("start.x", start_data["x"]),
        y_m=reader.number("start.y", start_data["y"]),
        theta_rad=math.radians(reader.number("start.theta_deg", start_data.get("theta_deg", 0.0))),
    )
    noise = StartNoise()
    if top.get("start_noise") is not None:
        noise_data = reader.mapping("start_noise", top["start_noise"], ("xy_m", "theta_deg"))
        noise = StartNoise(
            xy_m=reader.number("start_noise.xy_m", noise_data.get("xy_m", 0.0), low=0.0),
            theta_rad=math.radians(
                reader.number("start_noise.theta_deg", noise_data.get("theta_deg", 0.0), low=0.0)
            ),
        )
    goal = None
    if top.get("goal") is not None:
        goal_data = reader.mapping("goal", top["goal"], ("x", "y", "radius_m"), ("x", "y"))
        goal = reader.build(
            "goal",
            Goal,
            x_m=reader.number("goal.x", goal_data["x"]),
            y_m=reader.number("goal.y", goal_data["y"]),
            radius_m=goal_data.get("radius_m", 1.0),
        )
    try:
        return World(
            name=name,
            description=description,
            start=start,
            walls=walls,
            pillars=pillars,
            boxes=boxes,
            floor=floor,
            ceiling=ceiling,
            start_noise=noise,
            goal=goal,
            centreline=top.get("centreline"),
            time_limit_s=top.get("time_limit_s", 120.0),
            source=source,
            movers=movers,
        )
    except _FieldError as exc:
        raise reader.fail(exc.name, exc.detail) from None


def _texture_to_dict(texture: Texture) -> dict[str, Any]:
    data: dict[str, Any] = {"kind": texture.kind.value}
    for key in _TEXTURE_KEYS[texture.kind][1:]:
        data[key] = getattr(texture, key)
    return data


def world_to_dict(world: World) -> dict[str, Any]:
    """The world as a world-file mapping (DESIGN.md section 4): degrees, plain lists and numbers.

    ``world_from_dict(world_to_dict(world))`` rebuilds the world (angles up to the rounding of
    the degree conversion); ``yaml.safe_dump`` of it is a valid world file. Image paths are
    absolute.
    """

    def point(value: tuple[float, float]) -> list[float]:
        return [float(value[0]), float(value[1])]

    data: dict[str, Any] = {
        "name": world.name,
        "description": world.description,
        "walls": [
            {
                "points": [point(p) for p in wall.points],
                "height_m": wall.height_m,
                "texture": _texture_to_dict(wall.texture),
            }
            for wall in world.walls
        ],
        "pillars": [
            {
                "center": point(pillar.center),
                "radius_m": pillar.radius_m,
                "height_m": pillar.height_m,
                "texture": _texture_to_dict(pillar.texture),
            }
            for pillar in world.pillars
        ],
        "boxes": [
            {
                "center": point(box.center),
                "size_m": point(box.size_m),
                "yaw_deg": math.degrees(box.yaw_rad),
                "height_m": box.height_m,
                "texture": _texture_to_dict(box.texture),
            }
            for box in world.boxes
        ],
        "floor": None
        if world.floor is None
        else {"texture": _texture_to_dict(world.floor.texture)},
        "ceiling": None
        if world.ceiling is None
        else {
            "texture": _texture_to_dict(world.ceiling.texture),
            "height_m": world.ceiling.height_m,
        },
        "start": {
            "x": world.start.x_m,
            "y": world.start.y_m,
            "theta_deg": math.degrees(world.start.theta_rad),
        },
        "start_noise": {
            "xy_m": world.start_noise.xy_m,
            "theta_deg": math.degrees(world.start_noise.theta_rad),
        },
        "goal": None
        if world.goal is None
        else {"x": world.goal.x_m, "y": world.goal.y_m, "radius_m": world.goal.radius_m},
        "centreline": None if world.centreline is None else [point(p) for p in world.centreline],
        "time_limit_s": world.time_limit_s,
    }
    if world.movers:  # static worlds' files stay as they were
        data["movers"] = [_mover_to_dict(mover) for mover in world.movers]
    return data


def _mover_to_dict(mover: Mover) -> dict[str, Any]:
    data: dict[str, Any] = {"kind": mover.kind.value}
    if mover.radius_m is not None:
        data["radius_m"] = mover.radius_m
    if mover.size_m is not None:
        data["size_m"] = [float(mover.size_m[0]), float(mover.size_m[1])]
    data.update(
        height_m=mover.height_m,
        texture=_texture_to_dict(mover.texture),
        path=[[float(x), float(y)] for x, y in mover.path],
        speed_mps=mover.speed_mps,
        start_delay_s=mover.start_delay_s,
        loop=mover.loop.value,
    )
    return data
