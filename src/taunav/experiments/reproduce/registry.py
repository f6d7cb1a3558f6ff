"""The study registry of ``taunav reproduce``: claims, studies, their ids and the ``--list``.

A :class:`Registry` maps study ids (``fig6.4``, ``figA.5``, ``claims``, ...) to functions
``run(out_dir, *, fast) -> list[Claim]`` that write their figure(s) into ``out_dir`` and return
the claims they checked. The registry is an immutable value: more studies plug in with
``registry.with_study(Study(...))``, so nothing is registered by import side effects.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

from taunav.errors import ConfigError

if TYPE_CHECKING:
    from collections.abc import Sequence

__all__ = [
    "ALL",
    "Claim",
    "Registry",
    "Study",
    "StudyFunction",
    "StudyResult",
    "Verdict",
    "listing",
    "verdict",
]

#: Selector for every registered study.
ALL = "all"


class Verdict(Enum):
    """Whether a measurement supports a statement of the thesis."""

    AGREE = "agree"
    DISAGREE = "disagree"


@dataclass(frozen=True)
class Claim:
    """One checked statement of the thesis.

    Attributes:
        claim_id: Short unique id, e.g. ``eig-6.5``.
        source: Where the thesis states it, e.g. ``ch. 6.1, eq. (6.5)``.
        statement: What the thesis states (as printed).
        measured: What was measured, with numbers.
        verdict: Whether the printed statement agrees with the measurement.
        corrected: The measurement after the errata, when the printed form disagrees.
        corrected_verdict: Verdict of the corrected form (set together with ``corrected``).
        erratum: ERRATA.md entry id, e.g. ``E2``.
    """

    claim_id: str
    source: str
    statement: str
    measured: str
    verdict: Verdict
    corrected: str = ""
    corrected_verdict: Verdict | None = None
    erratum: str = ""

    def __post_init__(self) -> None:
        for name in ("claim_id", "source", "statement", "measured"):
            if not getattr(self, name):
                msg = f"Claim.{name}: expected a non-empty string"
                raise ConfigError(msg)
        if bool(self.corrected) != (self.corrected_verdict is not None):
            msg = f"Claim {self.claim_id}: corrected and corrected_verdict go together"
            raise ConfigError(msg)

    @property
    def final_verdict(self) -> Verdict:
        """The verdict after errata (the printed one when there is no correction)."""
        return self.corrected_verdict or self.verdict


class StudyFunction(Protocol):
    """Runs a study: writes its figures into ``out_dir`` and returns the claims it checked."""

    def __call__(self, out_dir: Path, *, fast: bool) -> list[Claim]:
        """Run the study."""
        ...


@dataclass(frozen=True)
class Study:
    """A registered figure or claims study.

    Attributes:
        study_id: Id on the command line, e.g. ``fig6.4``.
        title: What it reproduces, e.g. ``Thesis fig. 6.4: ...``.
        run: The function.
        figures: File names it writes into the output directory.
    """

    study_id: str
    title: str
    run: StudyFunction
    figures: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.study_id or self.study_id == ALL or any(c.isspace() for c in self.study_id):
            msg = f"Study.study_id: expected a non-empty id without spaces, not {ALL!r}"
            raise ConfigError(msg)


@dataclass(frozen=True)
class Registry:
    """An immutable, ordered collection of studies."""

    studies: tuple[Study, ...] = ()

    def __post_init__(self) -> None:
        ids = [s.study_id for s in self.studies]
        duplicates = sorted({i for i in ids if ids.count(i) > 1})
        if duplicates:
            msg = f"Registry: duplicate study ids {duplicates}"
            raise ConfigError(msg)

    def ids(self) -> tuple[str, ...]:
        """Registered ids, in order."""
        return tuple(s.study_id for s in self.studies)

    def with_study(self, study: Study) -> Registry:
        """A new registry with ``study`` appended.

        Raises:
            ConfigError: If its id is already registered.
        """
        return Registry((*self.studies, study))

    def resolve(self, selection: Sequence[str]) -> tuple[Study, ...]:
        """Studies for a selection of ids (``all`` = every study), in registry order.

        Raises:
            ConfigError: Naming the unknown ids and listing the valid ones.
        """
        wanted = set(selection) if selection else {ALL}
        unknown = sorted(wanted - set(self.ids()) - {ALL})
        if unknown:
            valid = ", ".join((ALL, *self.ids()))
            msg = f"unknown figure id {', '.join(unknown)}; valid ids: {valid}"
            raise ConfigError(msg)
        if ALL in wanted:
            return self.studies
        return tuple(s for s in self.studies if s.study_id in wanted)


@dataclass(frozen=True)
class StudyResult:
    """The outcome of one study run.

    Attributes:
        study: The study.
        claims: The claims it checked.
        files: Paths it wrote.
    """

    study: Study
    claims: tuple[Claim, ...]
    files: tuple[Path, ...] = field(default=())


def verdict(ok: bool) -> Verdict:  # noqa: FBT001  (a predicate turned into a verdict)
    """AGREE if ``ok``, else DISAGREE."""
    return Verdict.AGREE if ok else Verdict.DISAGREE


def listing(registry: Registry) -> list[str]:
    """The lines of ``taunav reproduce --list``: each study's id and title, in order."""
    return [f"{study.study_id:8s} {study.title}" for study in registry.studies]
