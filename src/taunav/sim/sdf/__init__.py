"""Import Gazebo SDF worlds (``.world``, SDF 1.4-1.7) as taunav world descriptions.

The thesis's simulations ran in Gazebo worlds (ch. 4.3.1, 8); this module turns such a file
into the world dictionary of DESIGN.md section 4, so the built-in simulator can drive in it.

What is read: every ``<world><model>`` (nested models too) and ``<world><include>``; a model's
``<pose>``, its links' ``<pose>`` and their ``<visual>`` (or, for a link without visuals,
``<collision>``) ``<pose>`` and ``<geometry>``; ``<material><script><name>`` or
``<material><diffuse>``. A pose is ``x y z roll pitch yaw`` (metres, radians; extrinsic
roll-pitch-yaw, ``R = Rz(yaw) Ry(pitch) Rx(roll)``; ``degrees="true"`` is honoured) and poses
compose as model ∘ link ∘ visual. When the file holds a ``<state>`` (Gazebo saves one with the
world), its model and link poses win: they are where things were when the world was saved, and
Gazebo itself loads them. Frames named by ``relative_to`` / ``frame`` other than the parent are
not resolved (the parent is assumed).

How geometry maps (thresholds in metres):

* box, thin (plan side < 0.3) and tall (top >= 1.0) -> a wall: a 2-point polyline along the box's
  centre line (its thickness is dropped). Collinear walls that overlap or touch (gap <= 0.05,
  same height and material) are merged into one, so Gazebo's 3 m wall pieces become one wall.
* box lying on the ground (top < 0.2) and large (plan area >= 25 m²) -> the floor (its colour;
  a floor texture would put flow features on the ground). Other boxes lower than 0.1 (ground
  markings) and boxes wholly above 2.0 (ceilings, beams: the simulator's surfaces all stand on
  the floor) are skipped.
* any other box -> a box obstacle; cylinder (vertical) and sphere -> a pillar; a horizontal
  cylinder -> a box of its footprint. Everything stands on the floor: height = top of the shape.
* planes (ground_plane) and lights (sun) are skipped silently.
* meshes cannot be rendered. A model whose name or mesh URI names a known model is approximated
  (``MESH_RULES``: trees -> pillars with a bark-like noise texture, people -> pillars, cars -> a
  4.5 m x 1.8 m box, truss_bridge -> two side railings, houses and fountains -> a box / pillar of
  guessed size); any other mesh is skipped. Either way one :class:`SdfImportWarning` per model
  says what was done.

Materials map to textures through ``MATERIAL_TEXTURES`` and a rule for the thesis's Bernoulli
materials: a name containing ``Bernoulli`` gets ``p`` from a number word in it (``Three`` 0.03,
``Five`` 0.05, ``Ten`` 0.10, ...) or a number (``0.05``, or ``5`` meaning 5 %). An unknown
material becomes uniform gray with one warning.

Start: the pose of a model named like a robot (``jackal``, ``husky``, ``turtlebot``,
``ridgeback``, ``warthog``, ``robot``) if there is one (the model itself is dropped), else the
origin facing +x (Gazebo spawns a robot there by default); the ``description`` says which.
Imported worlds have no goal and no centreline.

The modules, in the order the import runs through them:

* :mod:`~taunav.sim.sdf.parse` — the XML, numbers, poses and the saved ``<state>``;
* :mod:`~taunav.sim.sdf.materials` — materials -> textures;
* :mod:`~taunav.sim.sdf.meshes` — mesh models -> approximating shapes (``MESH_RULES``);
* :mod:`~taunav.sim.sdf.models` — models and includes -> walls, pillars, boxes, floor, start;
* :mod:`~taunav.sim.sdf.convert` — wall merging, the start, the world dictionary.
"""

from __future__ import annotations

from taunav.sim.sdf.convert import load_sdf_world, world_dict_from_sdf
from taunav.sim.sdf.materials import MATERIAL_TEXTURES
from taunav.sim.sdf.meshes import MESH_RULES, MeshRule
from taunav.sim.sdf.models import ROBOT_MODEL_PATTERN
from taunav.sim.sdf.parse import SdfImportWarning

__all__ = [
    "MATERIAL_TEXTURES",
    "MESH_RULES",
    "ROBOT_MODEL_PATTERN",
    "MeshRule",
    "SdfImportWarning",
    "load_sdf_world",
    "world_dict_from_sdf",
]
