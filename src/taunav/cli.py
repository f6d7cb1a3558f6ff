"""The ``taunav`` command line (DESIGN.md section 7).

Each sub-command lives in ``taunav.commands.<name>`` with ``add_arguments(parser)`` and
``main(args) -> int``; this module only builds the parser and dispatches. Usage errors exit 2
with one line; a :class:`~taunav.errors.TaunavError` escaping a command is printed as one line
and exits 2 as well, never as a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import TYPE_CHECKING, NoReturn, Protocol, cast

from taunav import __version__
from taunav.errors import TaunavError

if TYPE_CHECKING:
    from collections.abc import Sequence

__all__ = ["COMMANDS", "build_parser", "main"]

#: (name, one-line help) of every sub-command, in the order ``taunav --help`` lists them.
COMMANDS: tuple[tuple[str, str], ...] = (
    ("worlds", "list bundled worlds, or import a Gazebo .world file"),
    ("run", "one closed-loop episode: metrics.json, trajectory, plots, camera video"),
    ("suite", "closed-loop episodes over worlds and seeds: a table and suite.json"),
    ("flow", "perception on a video or image folder: taus.csv and annotated.mp4"),
    ("replay", "perception and controller on a recorded bag: replay.mcap, taus.csv, timeline.png"),
    ("maps", "flow and tau maps of a world, bag, video or images: per region, heat map, keypoints"),
    ("scenes", "the scene classifier vs the world's geometry: confusion, delays, thresholds"),
    ("reproduce", "the thesis's figures and claims, with a report"),
    ("sweep", "closed-loop sweeps over worlds, seeds and config keys (local or Ray); 'sweep plot'"),
)


class _Command(Protocol):
    def add_arguments(self, parser: argparse.ArgumentParser) -> None: ...

    def main(self, args: argparse.Namespace) -> int: ...


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line on stderr and exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def _load(name: str) -> _Command:
    return cast("_Command", importlib.import_module(f"taunav.commands.{name}"))


def build_parser() -> argparse.ArgumentParser:
    """The full parser with every sub-command."""
    parser = _Parser(
        prog="taunav",
        description="Camera-only robot navigation with time-to-transit motion primitives.",
    )
    parser.add_argument("--version", action="version", version=f"taunav {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, help_text in COMMANDS:
        command_parser = sub.add_parser(name, help=help_text, description=help_text)
        _load(name).add_arguments(command_parser)
        command_parser.set_defaults(_command=name)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``taunav`` with ``argv`` (default: ``sys.argv[1:]``) and return the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return _load(args._command).main(args)
    except TaunavError as exc:
        print(f"taunav {args._command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"taunav {args._command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
