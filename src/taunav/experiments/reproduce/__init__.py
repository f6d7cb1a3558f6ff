"""Regenerate the thesis's figures and check its claims: ``taunav reproduce``.

A :class:`Registry` maps study ids (``fig6.4``, ``figA.5``, ``claims``, ...) to functions
``run(out_dir, *, fast) -> list[Claim]`` that write their figure(s) into ``out_dir`` and return
the claims they checked. :func:`reproduce` runs a selection and writes ``REPORT.md``: for every
claim, what the thesis states, what was measured, and whether they agree, both as printed and
after the errata of ``ERRATA.md``.

The built-in studies (:func:`default_registry`) are the Eulerian ones of ch. 6-8 and appendix A
and the Lagrangian ones of ch. 3.2.1 and appendix A (:func:`lagrangian_studies`). More studies
plug in with ``default_registry().with_study(Study(...))``; the registry is an immutable value,
so nothing is registered by import side effects.

Modules, each importing only those listed before it:

- :mod:`.registry`: claims, verdicts, studies, the registry and the ``--list`` lines.
- :mod:`.figures`: a titled, captioned matplotlib figure and its atomic PNG.
- :mod:`.params`: the parameters chosen where the thesis prints none (ch. 6-8).
- :mod:`.report`: REPORT.md.
- :mod:`.trajectories`: Eulerian trajectories shared by ch. 6 and 7.
- :mod:`.lagrangian`: the simulations of the Lagrangian studies (subpackage).
- one module per chapter or study: :mod:`.chapter3_ttt` (figs. 3.4-3.6),
  :mod:`.chapter3_spa_timing` (``ttt-alpha-beta``), :mod:`.chapter6_tau_balancing`
  (figs. 6.4-6.6), :mod:`.chapter7_single_wall` (figs. 7.4-7.5), :mod:`.chapter8_turns`
  (fig. 8.6), :mod:`.claims` (``claims``, ch. 6-8 without figures), :mod:`.appendix_a_density`
  (figs. A.4-A.6), :mod:`.appendix_a_measured` (``figA.meas``).
- :mod:`.catalogue`: the built-in studies in thesis order.
- :mod:`.runner`: running a selection and writing the report.
"""

from __future__ import annotations

from taunav.experiments.reproduce.catalogue import default_registry, lagrangian_studies
from taunav.experiments.reproduce.registry import (
    Claim,
    Registry,
    Study,
    StudyFunction,
    StudyResult,
    Verdict,
    listing,
)
from taunav.experiments.reproduce.report import render_report, write_report
from taunav.experiments.reproduce.runner import reproduce, run_studies

__all__ = [
    "Claim",
    "Registry",
    "Study",
    "StudyFunction",
    "StudyResult",
    "Verdict",
    "default_registry",
    "lagrangian_studies",
    "listing",
    "render_report",
    "reproduce",
    "run_studies",
    "write_report",
]
