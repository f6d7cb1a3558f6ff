"""``taunav reproduce``: the thesis's figures as PNG files and a REPORT.md of its claims."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import argparse

__all__ = ["add_arguments", "main"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``taunav reproduce``."""
    parser.add_argument(
        "figures",
        nargs="*",
        metavar="FIGURE",
        help="figure ids (fig6.4, fig7.5, figA.5, claims, ...) or 'all' (default: all)",
    )
    parser.add_argument(
        "--out", type=Path, default=None, help="output folder (default out/reproduce)"
    )
    parser.add_argument("--list", action="store_true", help="list the figure ids and exit")
    parser.add_argument(
        "--fast", action="store_true", help="fewer samples and coarser grids (for CI)"
    )


def main(args: argparse.Namespace) -> int:
    """Run the selected studies, write their PNGs and REPORT.md, print a one-line summary each."""
    from taunav.errors import TaunavError
    from taunav.experiments.reproduce import Verdict, default_registry, listing, reproduce

    registry = default_registry()
    if args.list:
        for line in listing(registry):
            print(line)
        return 0
    out = Path("out/reproduce") if args.out is None else Path(args.out)
    if out.exists() and not out.is_dir():
        print(
            f"taunav reproduce: error: --out {out} exists and is not a directory", file=sys.stderr
        )
        return 2
    try:
        registry.resolve(args.figures)
    except TaunavError as exc:
        print(f"taunav reproduce: error: {exc}", file=sys.stderr)
        return 2
    start = time.perf_counter()
    try:
        results = reproduce(args.figures, out_dir=out, fast=args.fast, registry=registry)
    except OSError as exc:
        print(f"taunav reproduce: error: cannot write to {out}: {exc}", file=sys.stderr)
        return 2
    for result in results:
        claims = result.claims
        printed = sum(c.verdict is Verdict.AGREE for c in claims)
        final = sum(c.final_verdict is Verdict.AGREE for c in claims)
        print(
            f"{result.study.study_id:8s} {len(claims):2d} claims: {printed} agree as printed, "
            f"{final} after errata; {', '.join(p.name for p in result.files) or 'no figure'}"
        )
    print(
        f"wrote {out / 'REPORT.md'} in {time.perf_counter() - start:.1f} s",
        file=sys.stderr,
    )
    return 0
