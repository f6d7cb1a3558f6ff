"""The layers of taunav.ros: robot-side nodes never load the simulator; only the sim nodes do.

A robot runs the perception and control nodes; it has no use for the renderer, the worlds or
the experiment runner, and should not import them. The simulator-as-a-robot nodes
(:mod:`taunav.ros.sim_core` and its two adapters) are the only ROS modules that may. Runs in
the main venv (neither rclpy nor rospy is imported by these modules at import time).
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

ROS = Path(__file__).resolve().parents[2] / "src" / "taunav" / "ros"

#: Modules a robot imports to run the flow, tau, controller, combined and maps nodes.
ROBOT_SIDE = (
    "taunav.ros",
    "taunav.ros.convert",
    "taunav.ros.core",
    "taunav.ros.msgdefs",
    "taunav.ros.nodes",
    "taunav.ros.nodes.maps",
    "taunav.ros.options",
    "taunav.ros.params",
    "taunav.ros.ros1.maps_node",
    "taunav.ros.ros1.messages",
    "taunav.ros.ros1.msgs",
    "taunav.ros.ros1.nodes",
    "taunav.ros.ros1.parameters",
    "taunav.ros.ros1.runtime",
    "taunav.ros.ros2.maps_node",
    "taunav.ros.ros2.messages",
    "taunav.ros.ros2.nodes",
    "taunav.ros.ros2.parameters",
    "taunav.ros.ros2.runtime",
)
#: The simulator node: its core and its two adapters.
SIM_NODE = ("taunav.ros.sim_core", "taunav.ros.ros1.sim_node", "taunav.ros.ros2.sim_node")
FORBIDDEN = ("taunav.sim", "taunav.experiments")


def _loaded(modules: tuple[str, ...]) -> list[str]:
    """The taunav.sim* / taunav.experiments* modules a fresh interpreter has after importing."""
    code = (
        "import importlib, json, sys\n"
        f"for name in {list(modules)!r}:\n"
        "    importlib.import_module(name)\n"
        f"print(json.dumps(sorted(m for m in sys.modules if m.startswith({FORBIDDEN!r}))))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    return list(json.loads(out.stdout))


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROS.parent.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _runtime_imports(path: Path) -> list[str]:
    """Modules of the module-level imports (not those under ``if TYPE_CHECKING``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found: list[str] = []
    for statement in tree.body:
        if isinstance(statement, ast.ImportFrom) and statement.module:
            found.append(statement.module)
        elif isinstance(statement, ast.Import):
            found.extend(alias.name for alias in statement.names)
    return found


def test_robot_side_ros_modules_load_neither_the_simulator_nor_the_experiments() -> None:
    assert _loaded(ROBOT_SIDE) == []


def test_the_sim_node_does_load_the_simulator() -> None:
    # The probe above can see what it looks for.
    assert "taunav.sim.env" in _loaded(SIM_NODE)


def test_only_the_sim_core_imports_the_simulator() -> None:
    # Configuration comes from taunav.config; the adapters reach the simulator through the core.
    importers: dict[str, list[str]] = {}
    for path in sorted(ROS.rglob("*.py")):
        for source in _runtime_imports(path):
            if source.startswith(FORBIDDEN):
                importers.setdefault(_module_name(path), []).append(source)
    assert set(importers) == {"taunav.ros.sim_core"}, importers
    assert all(source.startswith("taunav.sim") for source in importers["taunav.ros.sim_core"])
    assert {_module_name(p) for p in ROS.rglob("*.py")} >= {*ROBOT_SIDE, *SIM_NODE}
