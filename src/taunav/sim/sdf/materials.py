"""SDF materials -> textures: Gazebo script names, diffuse colours and the Bernoulli materials.

``MATERIAL_TEXTURES`` maps script names; the rule for the thesis's Bernoulli material names and
for unknown materials is in :mod:`taunav.sim.sdf`.
"""

from __future__ import annotations

import re
import warnings
from typing import TYPE_CHECKING, Any, Final

from taunav.sim.sdf.parse import SdfImportWarning, _floats

if TYPE_CHECKING:
    import xml.etree.ElementTree as ET
    from pathlib import Path

__all__ = ["MATERIAL_TEXTURES"]


def _uniform(gray: int) -> dict[str, Any]:
    return {"kind": "uniform", "gray": gray}


def _noise(scale_m: float) -> dict[str, Any]:
    return {"kind": "noise", "scale_m": scale_m}


def _checker(cell_m: float) -> dict[str, Any]:
    return {"kind": "checker", "cell_m": cell_m}


#: Gazebo material script names -> texture (seeds are added per surface). Gray levels are the
#: luminance of the material's diffuse colour in gazebo.material.
MATERIAL_TEXTURES: Final[dict[str, dict[str, Any]]] = {
    "gazebo/grey": _uniform(179),
    "gazebo/gray": _uniform(179),
    "gazebo/darkgrey": _uniform(45),
    "gazebo/darkgray": _uniform(45),
    "gazebo/white": _uniform(235),
    "gazebo/black": _uniform(10),
    "gazebo/flatblack": _uniform(10),
    "gazebo/red": _uniform(61),
    "gazebo/green": _uniform(120),
    "gazebo/blue": _uniform(23),
    "gazebo/yellow": _uniform(226),
    "gazebo/orange": _uniform(151),
    "gazebo/paintedwall": _uniform(200),
    # Natural, irregular surfaces: procedural noise at the size of their grain.
    "gazebo/wood": _noise(0.1),
    "gazebo/woodfloor": _noise(0.1),
    "gazebo/woodpallet": _noise(0.1),
    "gazebo/grass": _noise(0.1),
    "gazebo/grassfloor": _noise(0.1),
    # Regular, high-contrast patterns: a checker of about their period.
    "gazebo/bricks": _checker(0.25),
    "gazebo/ceilingtiled": _checker(0.6),
}

#: Floor gray used for materials that are textures (a floor carries no features).
_FLOOR_GRAY: Final = {"gazebo/grass": 90, "gazebo/grassfloor": 90}
_DEFAULT_FLOOR_GRAY: Final = 90
_UNKNOWN_GRAY: Final = 128
_NO_MATERIAL_GRAY: Final = 179  # Gazebo renders a visual without material light gray

_NUMBER_WORDS: Final = {
    "one": 0.01,
    "two": 0.02,
    "three": 0.03,
    "four": 0.04,
    "five": 0.05,
    "six": 0.06,
    "seven": 0.07,
    "eight": 0.08,
    "nine": 0.09,
    "ten": 0.10,
    "fifteen": 0.15,
    "twenty": 0.20,
    "thirty": 0.30,
    "fifty": 0.50,
}


def _bernoulli_p(name: str) -> float | None:
    lowered = name.lower()
    tail = lowered[lowered.find("bernoulli") + len("bernoulli") :]
    for word in re.findall(r"[a-z]+", tail):
        if word in _NUMBER_WORDS:
            return _NUMBER_WORDS[word]
    number = re.search(r"\d+(?:\.\d+)?", tail)
    if number is None:
        return None
    value = float(number.group())
    if "." not in number.group():
        value /= 100.0  # "5" in a material name means 5 %
    return value if 0.0 < value <= 1.0 else None


class _Materials:
    """Material -> texture, warning once per unknown material name."""

    def __init__(self, source: Path) -> None:
        self._source = source
        self._warned: set[str] = set()

    def _warn_once(self, name: str, detail: str) -> None:
        if name not in self._warned:
            self._warned.add(name)
            warnings.warn(f"{self._source}: {detail}", SdfImportWarning, stacklevel=4)

    def texture(self, material: ET.Element | None) -> dict[str, Any]:
        if material is None:
            return _uniform(_NO_MATERIAL_GRAY)
        name = (material.findtext("script/name") or "").strip()
        if name:
            return self._script_texture(name)
        diffuse = material.findtext("diffuse") or material.findtext("ambient")
        if diffuse:
            rgba = _floats(diffuse, count=4, where="<material><diffuse>")
            luminance = 0.299 * rgba[0] + 0.587 * rgba[1] + 0.114 * rgba[2]
            return _uniform(round(255 * min(max(luminance, 0.0), 1.0)))
        return _uniform(_NO_MATERIAL_GRAY)

    def _script_texture(self, name: str) -> dict[str, Any]:
        if "bernoulli" in name.lower():
            p = _bernoulli_p(name)
            if p is None:
                self._warn_once(name, f"material {name!r}: no density in the name; p = 0.05")
                p = 0.05
            return {"kind": "bernoulli", "p": p, "cell_m": 0.08}
        known = MATERIAL_TEXTURES.get(name.lower())
        if known is not None:
            return dict(known)
        if re.search(r"bark|branch|leaf|leaves", name, re.I):
            return _noise(0.08)
        self._warn_once(name, f"material {name!r} is unknown; uniform gray {_UNKNOWN_GRAY} used")
        return _uniform(_UNKNOWN_GRAY)

    @staticmethod
    def floor_gray(material: ET.Element | None) -> int:
        if material is None:
            return _DEFAULT_FLOOR_GRAY
        name = (material.findtext("script/name") or "").strip().lower()
        if name in _FLOOR_GRAY:
            return _FLOOR_GRAY[name]
        known = MATERIAL_TEXTURES.get(name)
        if known is not None and known["kind"] == "uniform":
            return int(known["gray"])
        return _DEFAULT_FLOOR_GRAY
