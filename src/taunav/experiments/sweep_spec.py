"""Sweep specifications: which worlds, seeds and configuration values a sweep runs.

A spec is a YAML mapping (see ``examples/sweeps/README.md``)::

    name: density                   # optional label
    description: ...                # optional
    worlds:                         # required, non-empty
      - corridor                    # a bundled id ...
      - my/world.yaml               # ... or a world file (relative to the spec's folder)
      - {family: bend, width_m: [2.0, 3.0], bend_deg: [45, 90], p: 0.05}   # generated
    seeds: 5                        # seeds 0..4, or an explicit list [0, 3, 7]
    config:                         # fixed overrides of every episode (dotted or nested)
      camera.width_px: 188
    grid:                           # full product of the listed values
      spa.alpha_s: [0.3, 0.4]
      world.p: [0.01, 0.05]         # rewrites every Bernoulli texture's p of id/path worlds
    random:                         # and/or a random sample (crossed with the grid)
      samples: 20
      seed: 0
      params:
        laws.kf: {uniform: [0.05, 0.5]}
        laws.km: {log_uniform: [0.005, 0.2]}
        robot.model: {choice: [unicycle, skid-steer]}

Sweep keys are the configuration keys of :class:`~taunav.experiments.episode.RunConfig`
(``taunav.config.config_keys``) plus ``world.p``. A family entry's list-valued parameters are
expanded into one world per combination; its parameters become ``world.<name>`` columns.
``world.p`` applied to a family sets its ``p`` (giving both is an error); applied to a bundled
or file world it rewrites the ``p`` of every Bernoulli texture (walls, pillars, boxes, floor,
ceiling) via :func:`~taunav.sim.world.world_from_dict`, keeping texture seeds, so only the
density changes.

Validation happens when the spec is read: an unknown key anywhere gets a "did you mean", every
listed value is coerced to its field's type (a value of the wrong type is an error naming the
key), every combination of values is checked against the configuration's own validation, and
empty or duplicated lists are refused. Errors are :class:`~taunav.errors.ConfigError` (or
:class:`~taunav.errors.WorldError` for a world) prefixed with the spec file.

Every task (world x parameter point x seed) has a key: a hash of the world entry, the seed and
the swept values, so results can be matched to tasks on resume. The spec itself has a hash over
its normalised form and the content of every world it names (:meth:`SweepSpec.spec_hash`).
"""

from __future__ import annotations

import enum
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.config import config_keys
from taunav.errors import ConfigError, TaunavError, WorldError, did_you_mean
from taunav.experiments.episode import RunConfig, run_config
from taunav.experiments.families import WorldFamily, family_parameters, family_world
from taunav.sim.world import (
    TextureKind,
    World,
    bundled_world_ids,
    load_world,
    world_from_dict,
    world_to_dict,
)
from taunav.yamlio import load_yaml_file

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence

__all__ = [
    "SAMPLE_COLUMN",
    "WORLD_KEYS",
    "Distribution",
    "ParamSampler",
    "RandomSpec",
    "SweepSpec",
    "SweepTask",
    "WorldEntry",
    "load_sweep_spec",
    "sweep_spec_from_dict",
    "with_bernoulli_p",
]

#: Sweep keys that change the world rather than the run configuration.
WORLD_KEYS: Final = ("world.p",)
#: Column holding the index of a random sample (present when the spec has ``random``).
SAMPLE_COLUMN: Final = "sample"

_TOP_KEYS: Final = ("name", "description", "worlds", "seeds", "config", "grid", "random")
_RANDOM_KEYS: Final = ("samples", "seed", "params")
_KEY_HEX: Final = 16

Pairs = tuple[tuple[str, Any], ...]


class Distribution(enum.Enum):
    """How a random sweep draws a parameter."""

    UNIFORM = "uniform"  # [lo, hi): uniform real
    LOG_UNIFORM = "log_uniform"  # [lo, hi), 0 < lo: uniform in log
    INT_UNIFORM = "int_uniform"  # [lo, hi] integers, both ends included
    CHOICE = "choice"  # one of the listed values, equally likely


def _suggest(name: str, options: Sequence[str]) -> str:
    return did_you_mean(name, options) or f"; expected one of {', '.join(options)}"


def _json_value(value: Any) -> Any:
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, tuple):
        return [_json_value(v) for v in value]
    return value


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _digest(data: Any) -> str:
    return hashlib.sha256(_canonical(data).encode("utf-8")).hexdigest()


def _read_back(config: object, key: str) -> Any:
    value = config
    for part in key.split("."):
        value = getattr(value, part)
    return _json_value(value)


def with_bernoulli_p(world: World, p: float) -> World:
    """``world`` with the density ``p`` of every Bernoulli texture replaced (seeds kept).

    Args:
        world: Any world.
        p: Texture density in [0, 1] (thesis 4.3.1).

    Raises:
        WorldError: If the world has no Bernoulli texture (the sweep would not change it) or p
            is out of range.
    """
    data = world_to_dict(world)
    textures = [wall["texture"] for wall in data["walls"]]
    textures += [pillar["texture"] for pillar in data["pillars"]]
    textures += [box["texture"] for box in data["boxes"]]
    textures += [data[s]["texture"] for s in ("floor", "ceiling") if data[s] is not None]
    bernoulli = [t for t in textures if t["kind"] == TextureKind.BERNOULLI.value]
    if not bernoulli:
        msg = f"world.p: world {world.name!r} has no bernoulli texture whose p could be swept"
        raise WorldError(msg)
    for texture in bernoulli:
        texture["p"] = p
    return world_from_dict(data, source=f"{world.source or world.name} with p={p:g}")


@dataclass(frozen=True)
class WorldEntry:
    """One world of a sweep: a bundled id, a world file, or one point of a generated family.

    Attributes:
        label: How result rows name it: the id or path as written in the spec, or
            ``family:<name>`` (or the entry's ``label``) for a generated world.
        ref: Bundled id or resolved path; None for a family.
        family: The family of a generated world; None otherwise.
        params: The family's parameters at this point (``(name, value)`` pairs, spec order).
    """

    label: str
    ref: str | None = None
    family: WorldFamily | None = None
    params: Pairs = ()

    def identity(self) -> dict[str, Any]:
        """What distinguishes this entry in task keys and the spec hash."""
        return {
            "label": self.label,
            "family": None if self.family is None else self.family.value,
            "params": dict(self.params),
        }

    def build(self, *, p: float | None = None) -> World:
        """The world, with Bernoulli density ``p`` if given (``world.p``).

        Raises:
            WorldError: If the world cannot be loaded or built.
        """
        if self.family is not None:
            params = dict(self.params)
            if p is not None:
                params["p"] = p
            return family_world(self.family, params)
        if self.ref is None:
            msg = f"world entry {self.label!r}: expected a family or a world id or path"
            raise WorldError(msg)
        world = load_world(self.ref)
        return world if p is None else with_bernoulli_p(world, p)


@dataclass(frozen=True)
class ParamSampler:
    """How a random sweep draws one key.

    Attributes:
        key: Sweep key.
        distribution: The distribution.
        values: (lo, hi) for the ranges; the options for CHOICE.
    """

    key: str
    distribution: Distribution
    values: tuple[Any, ...]

    def draw(self, rng: np.random.Generator) -> Any:
        """One value drawn from ``rng``."""
        if self.distribution is Distribution.CHOICE:
            return self.values[int(rng.integers(len(self.values)))]
        lo, hi = self.values
        if self.distribution is Distribution.INT_UNIFORM:
            return int(rng.integers(int(lo), int(hi) + 1))
        if self.distribution is Distribution.LOG_UNIFORM:
            return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
        return float(rng.uniform(lo, hi))


@dataclass(frozen=True)
class RandomSpec:
    """A random sample of parameter points.

    Attributes:
        samples: Number of points, >= 1.
        seed: Seed of the generator that draws them.
        params: One sampler per key, drawn in this order for each point.
    """

    samples: int
    seed: int
    params: tuple[ParamSampler, ...]

    def points(self) -> list[Pairs]:
        """The sampled points, ``(key, value)`` pairs plus ``(SAMPLE_COLUMN, index)``."""
        rng = np.random.default_rng(self.seed)
        return [
            (*((s.key, s.draw(rng)) for s in self.params), (SAMPLE_COLUMN, index))
            for index in range(self.samples)
        ]


@dataclass(frozen=True)
class SweepTask:
    """One episode of a sweep.

    Attributes:
        key: Hash of the world entry, seed and swept values (hex); unique within a sweep.
        world: The world entry.
        seed: Episode seed.
        world_p: ``world.p`` of this task, or None.
        overrides: Configuration overrides of the episode (fixed config plus swept values).
        columns: The row's leading columns: world, seed and every swept column (None where a
            column does not apply), in the spec's column order.
    """

    key: str
    world: WorldEntry
    seed: int
    world_p: float | None
    overrides: Pairs
    columns: Pairs

    def world_id(self) -> tuple[str, float | None]:
        """Which built world this task needs (tasks sharing it can share one World)."""
        return (_canonical(self.world.identity()), self.world_p)


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep.

    Attributes:
        name: Label of the study.
        description: Free text.
        worlds: World entries (families already expanded).
        seeds: Episode seeds.
        config: Fixed overrides of every episode, dotted keys, coerced values.
        grid: Swept keys and their values (coerced), expanded as a full product.
        random: Random sample crossed with the grid, or None.
        source: Where the spec came from (for messages).
    """

    name: str
    description: str
    worlds: tuple[WorldEntry, ...]
    seeds: tuple[int, ...]
    config: Pairs = ()
    grid: tuple[tuple[str, tuple[Any, ...]], ...] = ()
    random: RandomSpec | None = None
    source: str = "<spec>"

    def world_columns(self) -> tuple[str, ...]:
        """``world.<name>`` columns of the family parameters the entries set."""
        names: list[str] = []
        for entry in self.worlds:
            for name, _ in entry.params:
                if f"world.{name}" not in names:
                    names.append(f"world.{name}")
        return tuple(names)

    def swept_keys(self) -> tuple[str, ...]:
        """Every parameter column of the results, in order.

        Family parameters, grid keys, random keys, and ``sample`` when the spec draws random
        points.
        """
        keys = list(self.world_columns())
        keys += [k for k, _ in self.grid if k not in keys]
        if self.random is not None:
            keys += [s.key for s in self.random.params if s.key not in keys]
            keys.append(SAMPLE_COLUMN)
        return tuple(keys)

    def points(self) -> list[Pairs]:
        """The parameter points: the grid's product, crossed with the random sample."""
        keys = [k for k, _ in self.grid]
        grid_points: list[Pairs] = [
            tuple(zip(keys, values, strict=True))
            for values in itertools.product(*(v for _, v in self.grid))
        ]
        if self.random is None:
            return grid_points
        samples = self.random.points()
        return [g + s for g in grid_points for s in samples]

    def tasks(self) -> tuple[SweepTask, ...]:
        """Every episode, world-major, then parameter point, then seed.

        Raises:
            ConfigError: If a combination of values fails the configuration's validation (the
                message names the combination).
        """
        columns = self.swept_keys()
        fixed = dict(self.config)
        tasks: list[SweepTask] = []
        for point in _checked_points(self, fixed):
            params = dict(point)
            overrides = {**fixed, **_config_part(point)}
            for entry in self.worlds:
                world_values = {f"world.{name}": value for name, value in entry.params}
                p = params.get("world.p")
                row = {**dict.fromkeys(columns), **world_values, **params}
                for seed in self.seeds:
                    key = _digest({"world": entry.identity(), "seed": seed, "params": params})[
                        :_KEY_HEX
                    ]
                    tasks.append(
                        SweepTask(
                            key=key, world=entry, seed=seed,
                            world_p=None if p is None else float(p),
                            overrides=tuple(overrides.items()),
                            columns=(("world", entry.label), ("seed", seed),
                                     *((c, row[c]) for c in columns)),
                        )
                    )  # fmt: skip
        return tuple(_ordered(tasks, self))

    def to_dict(self) -> dict[str, Any]:
        """The normalised spec as JSON-ready data (what :meth:`spec_hash` covers)."""
        return {
            "name": self.name,
            "description": self.description,
            "worlds": [e.identity() for e in self.worlds],
            "seeds": list(self.seeds),
            "config": dict(self.config),
            "grid": {k: list(v) for k, v in self.grid},
            "random": None
            if self.random is None
            else {
                "samples": self.random.samples,
                "seed": self.random.seed,
                "params": {
                    s.key: {s.distribution.value: list(s.values)} for s in self.random.params
                },
            },
        }

    def spec_hash(self) -> str:
        """SHA-256 (hex) of the normalised spec and of the content of every world it names.

        Editing a world file the spec uses changes the hash as much as editing the spec.

        Raises:
            WorldError: If a world cannot be loaded.
        """
        return _digest({"spec": self.to_dict(), "worlds": self.world_digests()})

    def world_digests(self) -> list[str]:
        """SHA-256 (hex) of each world entry's built world, in entry order.

        Raises:
            WorldError: If a world cannot be loaded.
        """
        return [_digest(world_to_dict(entry.build())) for entry in self.worlds]


def _config_part(point: Pairs) -> dict[str, Any]:
    """The configuration keys of a parameter point (not world keys, not the sample index)."""
    return {k: v for k, v in point if k not in WORLD_KEYS and k != SAMPLE_COLUMN}


def _ordered(tasks: list[SweepTask], spec: SweepSpec) -> list[SweepTask]:
    """World-major order (tasks are generated point-major so each point is checked once)."""
    rank = {id(entry): index for index, entry in enumerate(spec.worlds)}
    return sorted(tasks, key=lambda t: rank[id(t.world)])  # stable: point, then seed order kept


def _checked_points(spec: SweepSpec, fixed: Mapping[str, Any]) -> list[Pairs]:
    points = spec.points()
    for point in points:
        overrides = {**fixed, **_config_part(point)}
        try:
            run_config(overrides)
        except ConfigError as exc:
            combo = ", ".join(f"{k}={v!r}" for k, v in point if k != SAMPLE_COLUMN)
            msg = f"{spec.source}: the combination {combo} is not a valid configuration: {exc}"
            raise ConfigError(msg) from None
    return points


# ------------------------------------------------------------------------------------ parsing


class _Parser:
    """Reads a spec mapping, naming the file and the field in every error."""

    def __init__(self, source: str, base_dir: Path | None, fixed: Mapping[str, Any]) -> None:
        self.source = source
        self.base_dir = base_dir
        self.fixed = dict(fixed)
        self.config_keys = config_keys(RunConfig())

    def fail(self, where: str, detail: str) -> ConfigError:
        return ConfigError(
            f"{self.source}: {where}: {detail}" if where else f"{self.source}: {detail}"
        )

    def check_key(self, where: str, key: object) -> str:
        """A valid sweep key (a config leaf or a WORLD_KEYS entry)."""
        if not isinstance(key, str) or not key:
            raise self.fail(where, f"expected a key such as 'spa.alpha_s', got {key!r}")
        if key.startswith("world."):
            if key not in WORLD_KEYS:
                hint = _suggest(key, WORLD_KEYS)
                detail = (
                    f"unknown world key {key!r}{hint} (family parameters go in the worlds entry)"
                )
                raise self.fail(where, detail)
            return key
        if key not in self.config_keys:
            try:
                run_config({key: None})
            except ConfigError as exc:
                raise self.fail(where, str(exc)) from None
            raise self.fail(where, f"unknown configuration key {key!r}")  # pragma: no cover
        return key

    def coerce(self, where: str, key: str, value: Any) -> Any:
        """``value`` converted to the type of ``key``'s field, JSON-ready."""
        if key == "world.p":
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or not (math.isfinite(value) and 0.0 <= value <= 1.0)
            ):
                raise self.fail(where, f"world.p: expected a number in [0, 1], got {value!r}")
            return float(value)
        if isinstance(value, dict | list):
            raise self.fail(where, f"{key}: expected a single value, got {value!r}")
        try:
            config = run_config({**self.fixed, key: value})
        except ConfigError as exc:
            # A value may clash with a default that another swept key changes (settle_s and
            # alpha_s): accept it alone here; tasks() checks every real combination.
            try:
                config = run_config({key: value})
            except ConfigError:
                raise self.fail(where, str(exc)) from None
        return _read_back(config, key)

    def values(self, where: str, key: str, raw: object) -> tuple[Any, ...]:
        if not isinstance(raw, list):
            detail = (
                f"expected a non-empty list of values, got {raw!r} (put a fixed value under "
                "'config:')"
            )
            raise self.fail(where, detail)
        if not raw:
            raise self.fail(where, "expected a non-empty list of values, got []")
        values = tuple(self.coerce(f"{where}[{i}]", key, v) for i, v in enumerate(raw))
        for index, value in enumerate(values):
            if value in values[:index]:
                raise self.fail(f"{where}[{index}]", f"value {raw[index]!r} is listed twice")
        return values

    # -- sections

    def config(self, raw: object) -> Pairs:
        if raw is None:
            return ()
        if not isinstance(raw, dict):
            raise self.fail("config", f"expected a mapping of configuration keys, got {raw!r}")
        flat = _flatten(raw)
        for key in flat:
            if key.startswith("world."):
                raise self.fail(f"config.{key}", "world keys are swept in grid or random")
            self.check_key(f"config.{key}", key)
        try:
            config = run_config(flat)
        except ConfigError as exc:
            raise self.fail("config", str(exc)) from None
        return tuple((key, _read_back(config, key)) for key in flat)

    def worlds(self, raw: object) -> tuple[WorldEntry, ...]:
        if not isinstance(raw, list) or not raw:
            raise self.fail(
                "worlds", f"expected a non-empty list of world ids, paths or families, got {raw!r}"
            )
        entries: list[WorldEntry] = []
        for index, item in enumerate(raw):
            where = f"worlds[{index}]"
            new = self.family(where, item) if isinstance(item, dict) else [self.world(where, item)]
            for entry in new:
                if any(e.identity() == entry.identity() for e in entries):
                    raise self.fail(
                        where, f"repeats world {entry.label!r} {dict(entry.params) or ''}".rstrip()
                    )
                entries.append(entry)
        return tuple(entries)

    def world(self, where: str, raw: object) -> WorldEntry:
        if not isinstance(raw, str) or not raw.strip():
            raise self.fail(where, f"expected a world id, a path or a family mapping, got {raw!r}")
        ref = raw
        if raw not in bundled_world_ids():
            path = Path(raw).expanduser()
            if not path.is_absolute() and self.base_dir is not None:
                path = self.base_dir / path
            ref = str(path) if path.is_file() else raw
        try:
            load_world(ref)
        except WorldError as exc:
            msg = f"{self.source}: {where}: {exc}"
            raise WorldError(msg) from None
        return WorldEntry(label=raw, ref=ref)

    def family(self, where: str, raw: Mapping[str, Any]) -> list[WorldEntry]:
        if "family" not in raw:
            raise self.fail(where, "a world mapping needs 'family' (one of corridor, bend)")
        names = [f.value for f in WorldFamily]
        if raw["family"] not in names:
            raise self.fail(
                f"{where}.family",
                f"unknown family {raw['family']!r}{_suggest(str(raw['family']), names)}",
            )
        family = WorldFamily(raw["family"])
        label = raw.get("label", f"family:{family.value}")
        if not isinstance(label, str) or not label.strip():
            raise self.fail(f"{where}.label", f"expected a non-empty string, got {label!r}")
        allowed = family_parameters(family)
        axes: list[tuple[str, tuple[Any, ...]]] = []
        for name, value in raw.items():
            if name in ("family", "label"):
                continue
            if name not in allowed:
                detail = f"unknown parameter of family {family.value}{_suggest(str(name), allowed)}"
                raise self.fail(f"{where}.{name}", detail)
            values = value if isinstance(value, list) else [value]
            if not values:
                raise self.fail(f"{where}.{name}", "expected a value or a non-empty list, got []")
            for v in values:
                if isinstance(v, bool) or not isinstance(v, int | float):
                    raise self.fail(f"{where}.{name}", f"expected numbers, got {v!r}")
            numbers = tuple(float(v) for v in values)
            if len(set(numbers)) != len(numbers):
                raise self.fail(f"{where}.{name}", f"a value is listed twice in {values!r}")
            axes.append((str(name), numbers))
        entries = []
        for combo in itertools.product(*(v for _, v in axes)):
            params = tuple(zip((n for n, _ in axes), combo, strict=True))
            try:
                family_world(family, dict(params))
            except WorldError as exc:
                msg = f"{self.source}: {where}: {exc}"
                raise WorldError(msg) from None
            entries.append(WorldEntry(label=label, family=family, params=params))
        return entries

    def seeds(self, raw: object) -> tuple[int, ...]:
        if isinstance(raw, int) and not isinstance(raw, bool):
            if raw < 1:
                raise self.fail("seeds", f"expected a count >= 1 or a list of seeds, got {raw}")
            return tuple(range(raw))
        if isinstance(raw, list) and raw:
            for value in raw:
                if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                    raise self.fail("seeds", f"expected integers >= 0, got {value!r}")
            if len(set(raw)) != len(raw):
                raise self.fail("seeds", f"a seed is listed twice in {raw!r}")
            return tuple(raw)
        raise self.fail("seeds", f"expected a count >= 1 or a non-empty list of seeds, got {raw!r}")

    def grid(self, raw: object, config: Pairs) -> tuple[tuple[str, tuple[Any, ...]], ...]:
        if not isinstance(raw, dict) or not raw:
            raise self.fail(
                "grid", f"expected a non-empty mapping of keys to lists of values, got {raw!r}"
            )
        fixed = dict(config)
        axes = []
        for key, values in raw.items():
            where = f"grid.{key}"
            name = self.check_key(where, key)
            if name in fixed:
                detail = f"{name} is also set in config (or --set); set it in one place"
                raise self.fail(where, detail)
            axes.append((name, self.values(where, name, values)))
        return tuple(axes)

    def random(self, raw: object, taken: Sequence[str], config: Pairs) -> RandomSpec:
        if not isinstance(raw, dict):
            raise self.fail("random", f"expected a mapping with samples, seed, params, got {raw!r}")
        for key in raw:
            if key not in _RANDOM_KEYS:
                raise self.fail(f"random.{key}", f"unknown key{_suggest(str(key), _RANDOM_KEYS)}")
        samples = raw.get("samples")
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
            raise self.fail("random.samples", f"expected an integer >= 1, got {samples!r}")
        seed = raw.get("seed", 0)
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise self.fail("random.seed", f"expected an integer >= 0, got {seed!r}")
        params = raw.get("params")
        if not isinstance(params, dict) or not params:
            raise self.fail(
                "random.params",
                f"expected a non-empty mapping of keys to distributions, got {params!r}",
            )
        fixed = dict(config)
        samplers = []
        for key, dist in params.items():
            where = f"random.params.{key}"
            name = self.check_key(where, key)
            if name in taken:
                raise self.fail(where, f"{name} is also in grid; sweep it in one place")
            if name in fixed:
                detail = f"{name} is also set in config (or --set); set it in one place"
                raise self.fail(where, detail)
            samplers.append(self.sampler(where, name, dist))
        spec = RandomSpec(samples=samples, seed=seed, params=tuple(samplers))
        for index, point in enumerate(spec.points()):
            for key, value in point:
                if key != SAMPLE_COLUMN:
                    self.coerce(f"random.params.{key} (sample {index})", key, value)
        return spec

    def sampler(self, where: str, key: str, raw: object) -> ParamSampler:
        names = [d.value for d in Distribution]
        if not isinstance(raw, dict) or len(raw) != 1:
            raise self.fail(
                where, f"expected one of {{{': [...]}, {'.join(names)}: [...]}}, got {raw!r}"
            )
        ((kind, args),) = raw.items()
        if kind not in names:
            raise self.fail(where, f"unknown distribution {kind!r}{_suggest(str(kind), names)}")
        distribution = Distribution(kind)
        if distribution is Distribution.CHOICE:
            return ParamSampler(key, distribution, self.values(f"{where}.choice", key, args))
        if (
            not isinstance(args, list)
            or len(args) != 2
            or any(isinstance(a, bool) or not isinstance(a, int | float) for a in args)
            or not all(math.isfinite(a) for a in args)
        ):
            raise self.fail(f"{where}.{kind}", f"expected [low, high] numbers, got {args!r}")
        lo, hi = args
        if distribution is Distribution.INT_UNIFORM:
            if not (isinstance(lo, int) and isinstance(hi, int) and lo <= hi):
                raise self.fail(f"{where}.{kind}", f"expected integers low <= high, got {args!r}")
        elif not lo < hi:
            raise self.fail(f"{where}.{kind}", f"expected low < high, got {args!r}")
        if distribution is Distribution.LOG_UNIFORM and lo <= 0:
            raise self.fail(f"{where}.{kind}", f"expected 0 < low < high, got {args!r}")
        return ParamSampler(key, distribution, (lo, hi))


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _check_world_p(parser: _Parser, worlds: Sequence[WorldEntry]) -> None:
    """``world.p`` is swept: no family may fix p, every other world needs a Bernoulli texture."""
    for entry in worlds:
        if entry.family is not None and any(n == "p" for n, _ in entry.params):
            detail = "world.p is swept and this family entry also sets p; set it in one place"
            raise parser.fail(f"worlds ({entry.label})", detail)
        if entry.family is None:
            try:
                with_bernoulli_p(entry.build(), 0.05)
            except WorldError as exc:
                raise parser.fail(f"worlds ({entry.label})", str(exc)) from None


def sweep_spec_from_dict(
    data: Mapping[str, Any],
    *,
    source: str = "<spec>",
    base_dir: Path | None = None,
    overrides: Mapping[str, Any] | None = None,
) -> SweepSpec:
    """Validate a spec mapping (the parsed YAML) into a :class:`SweepSpec`.

    Args:
        data: The spec.
        source: Name used in error messages (the file).
        base_dir: Folder that relative world paths are resolved against (the spec's folder);
            None = the current directory.
        overrides: Extra fixed configuration (``--set``), applied over the spec's ``config``.

    Raises:
        ConfigError: On an unknown key (with a "did you mean"), an empty or duplicated list, a
            value of the wrong type, or an invalid combination.
        WorldError: If a world cannot be found or built.
    """
    if not isinstance(data, dict):
        msg = f"{source}: expected a mapping with worlds, seeds and grid, got {type(data).__name__}"
        raise ConfigError(msg)
    parser = _Parser(source, base_dir, {})
    for key in data:
        if key not in _TOP_KEYS:
            raise parser.fail(str(key), f"unknown key{_suggest(str(key), _TOP_KEYS)}")
    for key in ("worlds", "seeds"):
        if key not in data:
            raise parser.fail(key, "missing required field")
    raw_config = data.get("config")
    if overrides:
        raw_config = {} if raw_config is None else raw_config
        if isinstance(raw_config, dict):
            raw_config = {**_flatten(raw_config), **_flatten(dict(overrides))}
    config = parser.config(raw_config)
    parser.fixed = dict(config)
    grid = parser.grid(data["grid"], config) if "grid" in data else ()
    random = None
    if "random" in data:
        random = parser.random(data["random"], [k for k, _ in grid], config)
    name = data.get("name", Path(source).stem)
    description = data.get("description", "")
    for field_name, value in (("name", name), ("description", description)):
        if not isinstance(value, str):
            raise parser.fail(field_name, f"expected a string, got {value!r}")
    worlds = parser.worlds(data["worlds"])
    swept = [k for k, _ in grid] + ([s.key for s in random.params] if random else [])
    if "world.p" in swept:
        _check_world_p(parser, worlds)
    spec = SweepSpec(
        name=name, description=description, worlds=worlds, seeds=parser.seeds(data["seeds"]),
        config=config, grid=grid, random=random, source=source,
    )  # fmt: skip
    spec.tasks()  # every combination is valid, or this names the first that is not
    return spec


def load_sweep_spec(
    path: str | os.PathLike[str], *, overrides: Mapping[str, Any] | None = None
) -> SweepSpec:
    """Read and validate a sweep spec file (YAML).

    Args:
        path: The spec file.
        overrides: Extra fixed configuration (``--set``), applied over the spec's ``config``.

    Raises:
        ConfigError: If the file is missing, not YAML, or fails validation.
        WorldError: If a world cannot be found or built.
    """
    file = Path(path)
    data = load_yaml_file(file, error=ConfigError, what="sweep spec")
    if data is None:
        msg = f"{file}: the file is empty; expected a mapping with worlds, seeds and grid"
        raise ConfigError(msg)
    try:
        return sweep_spec_from_dict(
            data, source=str(file), base_dir=file.resolve().parent, overrides=overrides
        )
    except TaunavError:
        raise
    except (TypeError, ValueError) as exc:  # pragma: no cover - defensive: report, not trace
        msg = f"{file}: {exc}"
        raise ConfigError(msg) from None
