"""SDF snippets and the hand-written world the SDF import tests share."""

from __future__ import annotations

import warnings
from pathlib import Path

from taunav.sim.sdf import SdfImportWarning, world_dict_from_sdf

GAZEBO = Path(__file__).resolve().parents[2] / "data" / "gazebo-worlds"

MATERIAL = """<material><script><uri>file://media/materials/scripts/gazebo.material</uri>
<name>{name}</name></script></material>"""


def box_link(name: str, pose: str, size: str, material: str = "BernoulliMix/Five") -> str:
    return f"""
      <link name='{name}'>
        <pose>{pose}</pose>
        <visual name='{name}_visual'>
          <pose>0 0 1.25 0 0 0</pose>
          <geometry><box><size>{size}</size></box></geometry>
          {MATERIAL.format(name=material)}
        </visual>
        <collision name='{name}_collision'>
          <pose>0 0 1.25 0 0 0</pose>
          <geometry><box><size>{size}</size></box></geometry>
        </collision>
      </link>"""


def sdf(body: str, *, state: str = "") -> str:
    return f"""<?xml version='1.0'?>
<sdf version='1.6'>
  <world name='default'>
    <include><uri>model://sun</uri></include>
    <include><uri>model://ground_plane</uri></include>
    {state}
    {body}
  </world>
</sdf>
"""


def write(tmp_path: Path, text: str, name: str = "test.world") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def quiet_import(path: Path) -> dict:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SdfImportWarning)
        return world_dict_from_sdf(path)


# The hand-written world: every kind of element the importer handles, with exact expectations.
HAND_WRITTEN = sdf(
    f"""
    <model name='walls'>
      <pose>1 2 0 0 0 1.5707963267948966</pose>
      {box_link("Wall_0", "0 0 0 0 0 0", "4 0.1 2.5")}
      {box_link("Wall_1", "0 -3 0 0 0 0", "3 0.15 2.5", "Gazebo/Grey")}
    </model>
    <model name='obstacle'>
      <pose>-2 3 0 0 0 0.5</pose>
      {box_link("box", "0 0 -0.75 0 0 0", "1 0.6 1", "My/Unknown")}
      {box_link("box2", "0 0 -0.75 0 0 0", "0.5 0.5 1", "My/Unknown")}
    </model>
    <model name='post'>
      <pose>3 -1 0 0 0 0</pose>
      <link name='link'>
        <visual name='v'><pose>0 0 1 0 0 0</pose>
          <geometry><cylinder><radius>0.2</radius><length>2</length></cylinder></geometry>
        </visual>
      </link>
    </model>
    <model name='statue'>
      <pose>8 8 0 0 0 0</pose>
      <link name='link'><visual name='v'>
        <geometry><mesh><uri>model://statue/meshes/statue.dae</uri></mesh></geometry>
      </visual></link>
    </model>
    <model name='jackal'>
      <pose>0.5 -0.5 0 0 0 0.3</pose>
      {box_link("base", "0 0 0 0 0 0", "0.5 0.4 0.2")}
    </model>
    <include>
      <uri>model://pine_tree</uri>
      <name>tree_a</name>
      <pose>5 5 0 0 0 0</pose>
    </include>
    """
)
