"""Fuzzing the configuration layer: ``--set KEY=VALUE`` options and ``--config`` YAML files.

Keys are drawn from the real ones (``config_keys(RunConfig())``), misspelt now and then;
values are any text for ``--set`` and any YAML data for files. Either a RunConfig comes out
with no NaN anywhere, or a ConfigError.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import strategies as st

from taunav.config import RunConfig
from taunav.config.overrides import (
    apply_overrides,
    config_keys,
    config_to_dict,
    load_overrides_file,
    parse_set_options,
)
from taunav.errors import ConfigError, TaunavError
from tests.fuzz.support import fuzz, no_nan, yaml_values

KEYS = config_keys(RunConfig())
keys = st.one_of(
    st.sampled_from(KEYS),
    st.sampled_from(KEYS).map(lambda key: key[:-1]),  # a typo
    st.sampled_from(sorted({key.split(".")[0] for key in KEYS})),  # a whole section
    st.text(max_size=10),
)
raw_values = st.one_of(
    st.text(max_size=16),
    st.sampled_from(["1e999", "-.inf", ".nan", "nan", "[1, 2", "{a: 1, a: 2}", "1" + "0" * 400,
                     "true", "~", "0x1f", "!!binary aGk=", "&a [*a]", "- 1\n- 2", "::"]),
    yaml_values.map(lambda v: yaml.safe_dump(v, default_flow_style=True).strip()),
)  # fmt: skip


def _apply(overrides: dict[str, Any]) -> None:
    try:
        config = apply_overrides(RunConfig(), overrides)
    except TaunavError as exc:
        _check_error(exc)
        return
    no_nan(config_to_dict(config))


def _check_error(error: TaunavError, source: str = "") -> None:
    """A configuration's error is a one-line ConfigError (naming the file, for a file)."""
    assert isinstance(error, ConfigError), repr(error)
    assert source in str(error), error


def _set(options: list[tuple[str, str]]) -> None:
    try:
        overrides = parse_set_options(f"{key}={value}" for key, value in options)
    except TaunavError as exc:
        _check_error(exc)
        return
    _apply(overrides)


test_set_options, test_set_options_deep = fuzz(
    st.lists(st.tuples(keys, raw_values), min_size=1, max_size=3)
)(_set)


def _file(text: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "config.yaml"
        path.write_text(text, encoding="utf-8")
        try:
            overrides = load_overrides_file(path)
        except TaunavError as exc:
            _check_error(exc, str(path))
            return
    _apply(overrides)


@st.composite
def config_texts(draw: st.DrawFn) -> str:
    """Nested sections of real keys with any values, as YAML, sometimes cut short."""
    tree: dict[str, Any] = {}
    for key in draw(st.lists(keys, max_size=4)):
        node = tree
        *sections, leaf = key.split(".") if key else [""]
        for section in sections:
            child = node.setdefault(section, {})
            node = child if isinstance(child, dict) else node
        node[leaf] = draw(yaml_values)
    text = yaml.safe_dump(tree)
    return text[: draw(st.integers(0, len(text)))] if draw(st.booleans()) else text


test_config_file, test_config_file_deep = fuzz(config_texts())(_file)


def test_a_400_digit_override_is_a_config_error() -> None:
    # The fuzzers' extreme case: a float field given an int beyond float range.
    # float() of it raised a bare OverflowError out of the --set coercion.
    with pytest.raises(ConfigError, match=r"spa.alpha_s: expected a finite number, got 1000"):
        apply_overrides(RunConfig(), parse_set_options(["spa.alpha_s=1" + "0" * 400]))
