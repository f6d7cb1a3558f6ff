"""Sweep specs read and validated: which worlds, seeds and configuration values a sweep runs.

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

Sweep keys are the configuration keys of :class:`~taunav.config.RunConfig`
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

The validated spec and its expansion into tasks are :mod:`taunav.experiments.sweep.spec`.
"""

from __future__ import annotations

import enum
import itertools
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

from taunav.config import config_keys
from taunav.errors import ConfigError, TaunavError, WorldError, did_you_mean
from taunav.experiments.episode import RunConfig, run_config
from taunav.experiments.families import WorldFamily, family_parameters, family_world
from taunav.experiments.sweep.spec import (
    SAMPLE_COLUMN,
    WORLD_KEYS,
    Distribution,
    Pairs,
    ParamSampler,
    RandomSpec,
    SweepSpec,
    WorldEntry,
    with_bernoulli_p,
)
from taunav.sim.world import bundled_world_ids, load_world
from taunav.yamlio import load_yaml_file

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence

__all__ = ["load_sweep_spec", "sweep_spec_from_dict"]


_TOP_KEYS: Final = ("name", "description", "worlds", "seeds", "config", "grid", "random")
_RANDOM_KEYS: Final = ("samples", "seed", "params")
#: Most episodes one spec may ask for (worlds x grid points x random samples x seeds): far above
#: any study (the bundled examples ask for a few hundred), far below what would exhaust memory
#: while the tasks are listed (``seeds: 1000000000`` did, before any episode ran).
MAX_RUNS: Final = 100_000


def _suggest(name: str, options: Sequence[str]) -> str:
    return did_you_mean(name, options) or f"; expected one of {', '.join(options)}"


def _json_value(value: Any) -> Any:
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, tuple):
        return [_json_value(v) for v in value]
    return value


def _read_back(config: object, key: str) -> Any:
    value = config
    for part in key.split("."):
        value = getattr(value, part)
    return _json_value(value)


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
            if raw > MAX_RUNS:
                raise self.fail("seeds", f"expected a count <= {MAX_RUNS}, got {raw}")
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
        if (
            isinstance(samples, bool)
            or not isinstance(samples, int)
            or not 1 <= samples <= MAX_RUNS
        ):
            detail = f"expected an integer in [1, {MAX_RUNS}], got {samples!r}"
            raise self.fail("random.samples", detail)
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
    seeds = parser.seeds(data["seeds"])
    counts = [len(worlds), *(len(values) for _, values in grid),
              1 if random is None else random.samples, len(seeds)]  # fmt: skip
    if math.prod(counts) > MAX_RUNS:
        detail = (
            f"{' x '.join(map(str, counts))} (worlds x grid values x random samples x seeds) = "
            f"{math.prod(counts)} runs; expected at most {MAX_RUNS}"
        )
        raise parser.fail("seeds", detail)
    swept = [k for k, _ in grid] + ([s.key for s in random.params] if random else [])
    if "world.p" in swept:
        _check_world_p(parser, worlds)
    spec = SweepSpec(
        name=name, description=description, worlds=worlds, seeds=seeds,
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
