"""The README's Development tree is the package as it is: every subpackage and module listed,
nothing listed that does not exist."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "taunav"


def _tree_block() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Development", 1)[1]
    block = section.split("```", 2)[1]
    lines = block.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("src/taunav/"))
    body = []
    for line in lines[start + 1 :]:
        if line and not line.startswith(" "):
            break  # tests/, benchmarks/, ...: the package ends here
        body.append(line)
    return body


def _listed() -> dict[str, set[str]]:
    """Folder (relative to src/taunav, "" for the top) -> names listed in it."""
    listed: dict[str, set[str]] = {"": set()}
    current = ""
    for line in _tree_block():
        tokens = re.findall(r"[\w./*-]+", line)
        entries = [t for t in tokens if t.endswith((".py", "/"))]
        if not entries:
            continue
        if line.startswith("  ") and not line.startswith("   ") and entries[0].endswith("/"):
            current = entries[0].rstrip("/")
            listed.setdefault(current, set())
            entries = entries[1:]
        elif line.startswith("  ") and not line.startswith("   "):
            current = ""
        listed[current].update(e.rstrip("/") for e in entries if "*" not in e)
    return listed


def _actual(folder: Path) -> set[str]:
    names = {p.name for p in folder.glob("*.py") if p.name != "__init__.py"}
    names |= {p.name for p in folder.iterdir() if (p / "__init__.py").is_file()}
    return names


def test_development_tree_lists_every_module() -> None:
    listed = _listed()
    assert listed, "README: no Development tree found"
    # every subpackage of taunav has its line, and the top-level modules are listed
    assert {n for n in _actual(PACKAGE) if not n.endswith(".py")} == set(listed) - {""}
    assert {n for n in _actual(PACKAGE) if n.endswith(".py")} == listed[""]
    for folder, names in listed.items():
        if not folder:
            continue
        actual = _actual(PACKAGE / folder)
        assert names == actual, (
            f"README Development, {folder}/: missing {sorted(actual - names)}, "
            f"not in the tree {sorted(names - actual)}"
        )
