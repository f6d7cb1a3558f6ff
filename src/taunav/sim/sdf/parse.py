"""Reading an SDF file: the XML, numbers, poses, the saved ``<state>``, mesh URIs and scales.

Poses become 4x4 transforms (the convention is in :mod:`taunav.sim.sdf`).
:class:`SdfImportWarning` is what the import reports for each thing it approximates or leaves
out.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from taunav.errors import WorldError

if TYPE_CHECKING:
    from pathlib import Path

__all__ = ["Matrix", "SdfImportWarning"]


Matrix = npt.NDArray[np.float64]


class SdfImportWarning(UserWarning):
    """Something in an SDF file was approximated or left out on import."""


def _rotation(roll: float, pitch: float, yaw: float) -> Matrix:
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    return np.asarray(rz @ ry @ rx, dtype=np.float64)


def _identity() -> Matrix:
    return np.eye(4, dtype=np.float64)


def _floats(text: str | None, *, count: int, where: str) -> list[float]:
    try:
        values = [float(v) for v in (text or "").split()]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        msg = f"{where}: expected {count} finite numbers, got {text!r}"
        raise WorldError(msg)
    return values


def _pose(element: ET.Element | None, *, where: str) -> Matrix:
    """4x4 transform of a ``<pose>`` child of ``element`` (identity when absent)."""
    transform = _identity()
    if element is None:
        return transform
    pose = element.find("pose")
    if pose is None:
        return transform
    values = _floats(pose.text, count=6, where=f"{where} <pose>")
    angles = values[3:]
    if pose.get("degrees", "false").strip().lower() in {"true", "1"}:
        angles = [math.radians(a) for a in angles]
    transform[:3, :3] = _rotation(*angles)
    transform[:3, 3] = values[:3]
    return transform


def _yaw(transform: Matrix) -> float:
    return math.atan2(float(transform[1, 0]), float(transform[0, 0]))


def _state_poses(world: ET.Element, *, where: str) -> dict[str, tuple[Matrix, dict[str, Matrix]]]:
    poses: dict[str, tuple[Matrix, dict[str, Matrix]]] = {}
    for state in world.findall("state"):
        for model in state.findall("model"):
            name = model.get("name", "")
            links = {
                link.get("name", ""): _pose(link, where=f"{where} state link {link.get('name')!r}")
                for link in model.findall("link")
                if link.find("pose") is not None
            }
            if model.find("pose") is not None:
                poses[name] = (_pose(model, where=f"{where} state model {name!r}"), links)
    return poses


def _mesh_uris(model: ET.Element) -> list[str]:
    return [(uri.text or "").strip() for uri in model.iter("uri") if uri.text]


def _mesh_scale(model: ET.Element, *, where: str) -> tuple[float, float, float]:
    scale = model.find(".//mesh/scale")
    if scale is None:
        return (1.0, 1.0, 1.0)
    sx, sy, sz = _floats(scale.text, count=3, where=f"{where} <mesh><scale>")
    return (abs(sx), abs(sy), abs(sz))


def _parse(path: Path) -> ET.Element:
    if not path.is_file():
        msg = f"{path}: no such SDF world file"
        raise WorldError(msg)
    try:
        root = ET.parse(path).getroot()  # noqa: S314 -- local files the user names
    except ET.ParseError as exc:
        msg = f"{path}: not a readable SDF (XML) file: {exc}"
        raise WorldError(msg) from None
    except OSError as exc:
        msg = f"{path}: cannot read: {exc.strerror or exc}"
        raise WorldError(msg) from None
    if root.tag != "sdf":
        msg = f"{path}: expected an <sdf> root element, got <{root.tag}>"
        raise WorldError(msg)
    return root
