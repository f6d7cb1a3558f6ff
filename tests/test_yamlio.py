"""The one YAML reader: safe, duplicate keys refused, one-line errors of the caller's class."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from taunav.errors import ConfigError, InputError, TaunavError, WorldError
from taunav.yamlio import load_yaml_file, load_yaml_text, parse_yaml_value

if TYPE_CHECKING:
    from pathlib import Path


@pytest.mark.parametrize("error", [ConfigError, InputError, WorldError])
def test_errors_are_the_callers_class(error: type[TaunavError]) -> None:
    with pytest.raises(error, match=r"^f\.yaml:3:1: key 'a' appears twice \(lines 1 and 3\)$"):
        load_yaml_text("a: 1\nb: 2\na: 3\n", source="f.yaml", error=error)
    with pytest.raises(error, match=r"^f\.yaml:2:1: not valid YAML: expected ',' or ']'"):
        load_yaml_text("a: [1\n", source="f.yaml", error=error)


def test_plain_data_and_what_yaml_allows() -> None:
    text = "base: &b {a: 1, b: 2}\nitem:\n  <<: *b\n  a: 3\nlist: [{a: 1}, {a: 1}]\n"
    assert load_yaml_text(text, source="f", error=ConfigError) == {
        "base": {"a": 1, "b": 2},
        "item": {"a": 3, "b": 2},  # a merge key may be overridden
        "list": [{"a": 1}, {"a": 1}],  # equal keys in different mappings
    }
    assert load_yaml_text("", source="f", error=ConfigError) is None


def test_duplicates_in_nested_and_flow_mappings() -> None:
    with pytest.raises(ConfigError, match=r"f:2:12: key 'k' appears twice \(lines 2 and 2\)"):
        load_yaml_text("top:\n  - {k: 1, k: 2}\n", source="f", error=ConfigError)
    with pytest.raises(ConfigError, match=r"f:3:1: key 1 appears twice"):
        load_yaml_text("1: a\n2: b\n1: c\n", source="f", error=ConfigError)


def test_safe_loader_refuses_objects() -> None:
    with pytest.raises(WorldError, match=r"^f:1:1: not valid YAML: could not determine"):
        load_yaml_text("!!python/object/apply:os.system ['true']\n", source="f", error=WorldError)


def test_file_errors_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"absent\.yaml: cannot read the calibration \("):
        load_yaml_file(tmp_path / "absent.yaml", error=InputError, what="calibration")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ConfigError, match=r"binary\.yaml: cannot read the file"):
        load_yaml_file(binary, error=ConfigError)
    good = tmp_path / "good.yaml"
    good.write_text("a: 1\n", encoding="utf-8")
    assert load_yaml_file(good, error=ConfigError) == {"a": 1}


def test_values_fall_back_to_text_but_refuse_duplicates() -> None:
    assert parse_yaml_value("0.5", source="--set a", error=ConfigError) == 0.5
    assert parse_yaml_value("[1, 2", source="--set a", error=ConfigError) == "[1, 2"
    assert parse_yaml_value("'quoted'", source="--set a", error=ConfigError) == "quoted"
    with pytest.raises(ConfigError, match=r"^--set a:1:8: key 'x' appears twice"):
        parse_yaml_value("{x: 1, x: 2}", source="--set a", error=ConfigError)
