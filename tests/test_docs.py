"""The generated references (docs/cli.md, docs/config.md) match the code they come from."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from taunav.cli import COMMANDS, build_parser
from taunav.config import config_keys
from taunav.experiments.episode import RunConfig

if TYPE_CHECKING:
    from types import ModuleType

ROOT = Path(__file__).resolve().parent.parent
REGENERATE = ".venv/bin/python scripts/gen_docs.py"


def gen_docs() -> ModuleType:
    spec = importlib.util.spec_from_file_location("gen_docs", ROOT / "scripts" / "gen_docs.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("gen_docs", module)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def generated() -> dict[str, str]:
    return gen_docs().outputs()


@pytest.mark.parametrize("name", ["docs/cli.md", "docs/config.md"])
def test_committed_file_is_what_the_generator_writes(generated: dict[str, str], name: str) -> None:
    path = ROOT / name
    assert path.is_file(), f"{name} is missing: run {REGENERATE}"
    assert path.read_text(encoding="utf-8") == generated[name], (
        f"{name} is out of date with the code: run {REGENERATE} and commit the result"
    )


def test_every_config_key_is_documented(generated: dict[str, str]) -> None:
    rows = {
        line.split("|")[1].strip().strip("`"): line
        for line in generated["docs/config.md"].splitlines()
        if line.startswith("| `")
    }
    for key in config_keys(RunConfig()):
        assert key in rows, f"{key} is not in docs/config.md"
        description = rows[key].rstrip(" |").rsplit("|", 1)[-1].strip()
        assert description, f"{key}: no description; add it to the Attributes of its class"


def test_every_command_and_option_is_documented(generated: dict[str, str]) -> None:
    text = generated["docs/cli.md"]
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, _ in COMMANDS:
        assert f"## taunav {name}\n" in text
        for action in sub.choices[name]._actions:
            for flag in action.option_strings:
                if flag not in ("-h", "--help"):
                    assert f"`{flag}`" in text, f"taunav {name} {flag} is not in docs/cli.md"


def test_generated_docs_name_nothing_outside_the_repository(generated: dict[str, str]) -> None:
    for name, text in generated.items():
        for needle in ("DESIGN.md", "THESIS-GUIDE", ".." + "/"):
            assert needle not in text, f"{name} names {needle}"
