"""The generated references (docs/cli.md, docs/config.md) match the code they come from."""

from __future__ import annotations

import dataclasses
import importlib.util
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import pytest
import yaml

from taunav.cli import COMMANDS, build_parser
from taunav.config import config_keys
from taunav.experiments.episode import TRAJECTORY_COLUMNS, RunConfig
from taunav.experiments.metrics import EpisodeMetrics
from taunav.experiments.suite import WorldSummary
from taunav.sim import world as world_module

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


def _section(text: str, heading: str) -> str:
    start = text.index(heading)
    end = text.find("\n## ", start + len(heading))
    return text[start : end if end >= 0 else len(text)]


def test_worlds_doc_lists_the_loaders_keys_and_its_example_loads() -> None:
    text = (ROOT / "docs" / "worlds.md").read_text(encoding="utf-8")
    top = _section(text, "## Top-level keys")
    documented = {line.split("|")[1].strip().strip("`") for line in top.splitlines()
                  if line.startswith("| `")}  # fmt: skip
    assert set(world_module._TOP_KEYS) <= documented
    textures = _section(text, "## Textures")
    for kind, keys in world_module._TEXTURE_KEYS.items():
        assert f"| `{kind.value}` |" in textures
        for key in keys:
            assert f"| `{key}` |" in textures, f"texture key {key} is not in docs/worlds.md"
    example = _section(text, "## A complete example").split("```yaml\n", 1)[1].split("```", 1)[0]
    world = world_module.world_from_dict(yaml.safe_load(example), source="docs/worlds.md")
    assert world.goal is not None
    assert world.centreline is not None


def test_metrics_doc_lists_every_output_key() -> None:
    text = (ROOT / "docs" / "metrics.md").read_text(encoding="utf-8")
    sections = {
        "## metrics.json": [f.name for f in dataclasses.fields(EpisodeMetrics)],
        "## trajectory.csv": list(TRAJECTORY_COLUMNS),
        "## suite.json": [f.name for f in dataclasses.fields(WorldSummary)],
    }
    for heading, keys in sections.items():
        section = _section(text, heading)
        for key in keys:
            assert f"| `{key}` |" in section, f"{key} is not in docs/metrics.md {heading}"
