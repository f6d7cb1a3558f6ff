"""A validated sweep spec and its expansion into tasks: worlds, grid points, random samples, seeds.

A spec is read and validated by :mod:`taunav.experiments.sweep.parse`; here it expands: the
grid's full product crossed with the random sample (:class:`RandomSpec`), every world entry
(:class:`WorldEntry`, ``world.p`` applied by :func:`with_bernoulli_p`) and every seed, into
:class:`SweepTask` values.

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
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.errors import ConfigError, WorldError
from taunav.experiments.episode import run_config
from taunav.experiments.families import WorldFamily, family_world
from taunav.sim.world import TextureKind, World, load_world, world_from_dict, world_to_dict

if TYPE_CHECKING:
    from collections.abc import Mapping

__all__ = [
    "SAMPLE_COLUMN",
    "WORLD_KEYS",
    "Distribution",
    "ParamSampler",
    "RandomSpec",
    "SweepSpec",
    "SweepTask",
    "WorldEntry",
    "with_bernoulli_p",
]


#: Sweep keys that change the world rather than the run configuration.
WORLD_KEYS: Final = ("world.p",)
#: Column holding the index of a random sample (present when the spec has ``random``).
SAMPLE_COLUMN: Final = "sample"


_KEY_HEX: Final = 16

Pairs = tuple[tuple[str, Any], ...]


class Distribution(enum.Enum):
    """How a random sweep draws a parameter."""

    UNIFORM = "uniform"  # [lo, hi): uniform real
    LOG_UNIFORM = "log_uniform"  # [lo, hi), 0 < lo: uniform in log
    INT_UNIFORM = "int_uniform"  # [lo, hi] integers, both ends included
    CHOICE = "choice"  # one of the listed values, equally likely


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _digest(data: Any) -> str:
    return hashlib.sha256(_canonical(data).encode("utf-8")).hexdigest()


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
