"""Recorded episodes as a glTF 2.0 animation (binary .glb) for Blender, Unity, Godot or three.js.

Axes. glTF is y-up and right-handed, in metres. The world's floor plane (x, y) maps to glTF's X, -Z
plane and height to +Y: glTF (X, Y, Z) = (x, height, -y). A heading theta (counter-clockwise from +x
seen from above) is a turn of theta about +Y. Blender's importer turns glTF's y-up back into z-up, so
there an object stands at Blender (x, y, height): the world's own coordinates.

Nodes carry the scene's object names: the agents and boxes (animated), the obstacles, the four walls
(`wall_south`, `wall_north`, `wall_west`, `wall_east`), `floor`, the floor zones, and a flat ghost
`goal_<box>` at each box goal. Heights (boxpush2d.render.meshes): walls WALL_HEIGHT, obstacles
OBSTACLE_HEIGHT, boxes BOX_HEIGHT, agents AGENT_HEIGHT, extruded from the scene's footprints.
Every node's origin is its body's centre on the floor, so an animator can swap in her own asset.

Meshes (`meshes`): "boxes" extrudes each footprint as it is (agents as 32-sided cylinders with a facing
marker on top, boxes as boxes, furniture and walls from their polygons); "simple" gives low-poly
stand-ins (8-sided agents, every obstacle as its bounding rectangle) for a scene where the proxies
are only placeholders.

Animations: one per episode, named `episode <i>`, with a translation and a rotation channel per body,
keyed at the decision rate (every recorded state) or at `fps`, linear interpolation; times start at
0. Its extras hold the episode's summary (success, return, the sum of each reward term, scene name,
seed). Episodes of different static layouts (a run's evaluation scenes differ) get one glTF scene each;
an animation's extras name its `scene_index`.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pygltflib as g

from boxpush2d.episodes import Episode
from boxpush2d.errors import BoxPushError
from boxpush2d.export.keyframes import check_fps, episode_summary, keyframes, rig_labels
from boxpush2d.files import atomic_path
from boxpush2d.render.meshes import (
    AGENT_HEIGHT,
    BOX_HEIGHT,
    OBSTACLE_HEIGHT,
    WALL_HEIGHT,
    agent_marker,
    arena_walls,
    circle,
    flat,
    prism,
)
from boxpush2d.scenes.geometry import obstacle_polygon, rect_polygon
from boxpush2d.scenes.spec import SceneSpec

GLTF_FILE = "animation.glb"
MESH_STYLES = ("boxes", "simple")
MARKER_COLOR = (250, 250, 250)
WALL_COLOR = (60, 60, 70)
FLOOR_COLOR = (225, 222, 214)
GOAL_COLOR = (40, 170, 70)
ZONE_LIFT = 0.002  # [m] zones lie just above the floor, later zones above earlier ones
GOAL_HEIGHT = 0.01  # [m] the goal ghost is a flat tile


def world_to_gltf(xyz: np.ndarray) -> np.ndarray:
    """(..., 3) world points (x, y, height) to glTF (X, Y, Z) = (x, height, -y)."""
    xyz = np.asarray(xyz, dtype=float)
    return np.stack([xyz[..., 0], xyz[..., 2], -xyz[..., 1]], axis=-1)


def heading_quaternion(theta) -> np.ndarray:
    """(..., 4) glTF quaternions (x, y, z, w) of a heading theta [rad]: a turn about +Y."""
    half = 0.5 * np.asarray(theta, dtype=float)
    zero = np.zeros_like(half)
    return np.stack([zero, np.sin(half), zero, np.cos(half)], axis=-1)


def _linear(rgb) -> list[float]:
    """An sRGB 0-255 colour as glTF's linear baseColorFactor."""
    c = np.asarray(rgb, dtype=float) / 255.0
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return [*map(float, lin), 1.0]


class _Builder:
    """Accumulates buffers, accessors, materials, meshes and nodes of one glTF."""

    def __init__(self):
        self.gltf = g.GLTF2(asset=g.Asset(generator="boxpush2d", version="2.0"))
        self.blob = bytearray()
        self._materials: dict[tuple, int] = {}

    def _view(self, data: bytes, target: int | None) -> int:
        self.blob.extend(b"\0" * (-len(self.blob) % 4))  # accessors start on 4-byte boundaries
        self.gltf.bufferViews.append(
            g.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(data), target=target)
        )
        self.blob.extend(data)
        return len(self.gltf.bufferViews) - 1

    def accessor(self, array: np.ndarray, kind: str, target: int | None = None, bounds: bool = False) -> int:
        array = np.ascontiguousarray(array)
        ctype = g.UNSIGNED_INT if array.dtype == np.uint32 else g.FLOAT
        view = self._view(array.tobytes(), target)
        flat_rows = array.reshape(len(array), -1)
        acc = g.Accessor(bufferView=view, componentType=ctype, count=len(array), type=kind)
        if bounds:
            acc.min, acc.max = flat_rows.min(axis=0).tolist(), flat_rows.max(axis=0).tolist()
        self.gltf.accessors.append(acc)
        return len(self.gltf.accessors) - 1

    def material(self, rgb, name: str) -> int:
        key = tuple(int(c) for c in rgb)
        if key not in self._materials:
            pbr = g.PbrMetallicRoughness(baseColorFactor=_linear(key), metallicFactor=0.0, roughnessFactor=0.9)
            self.gltf.materials.append(g.Material(name=name, pbrMetallicRoughness=pbr, doubleSided=False))
            self._materials[key] = len(self.gltf.materials) - 1
        return self._materials[key]

    def mesh(self, name: str, parts: list[tuple[tuple[np.ndarray, np.ndarray], tuple, str]]) -> int:
        """A mesh of primitives ((vertices (n, 3) world frame, faces), colour, material name)."""
        prims = []
        for (verts, faces), rgb, mat in parts:
            pos = self.accessor(world_to_gltf(verts).astype(np.float32), g.VEC3, g.ARRAY_BUFFER, bounds=True)
            idx = self.accessor(np.asarray(faces, dtype=np.uint32).ravel(), g.SCALAR, g.ELEMENT_ARRAY_BUFFER)
            prims.append(
                g.Primitive(attributes=g.Attributes(POSITION=pos), indices=idx, material=self.material(rgb, mat))
            )
        self.gltf.meshes.append(g.Mesh(name=name, primitives=prims))
        return len(self.gltf.meshes) - 1

    def node(self, name: str, mesh: int | None = None, xy=(0.0, 0.0), theta: float = 0.0, children=None) -> int:
        node = g.Node(name=name, mesh=mesh, children=list(children or []))
        if any(xy):
            node.translation = world_to_gltf([xy[0], xy[1], 0.0]).tolist()
        if theta:
            node.rotation = heading_quaternion(theta).tolist()
        self.gltf.nodes.append(node)
        return len(self.gltf.nodes) - 1

    def save(self, path: Path) -> Path:
        self.gltf.buffers = [g.Buffer(byteLength=len(self.blob))]
        self.gltf.set_binary_blob(bytes(self.blob))
        path = Path(path)
        with atomic_path(path) as tmp:  # a reader never sees half a file; the umask's mode, not 0600
            self.gltf.save_binary(str(tmp))
        return path


def _local(poly, centre) -> np.ndarray:
    return np.asarray(poly, dtype=float) - np.asarray(centre, dtype=float)


def _static_layout(scene: SceneSpec) -> dict[str, Any]:
    """What the meshes depend on: everything but the bodies' starting poses (the animation moves them)."""
    d = scene.to_dict()
    for key in ("agents", "boxes"):
        d[key] = [{k: v for k, v in b.items() if k not in ("position", "angle")} for b in d.get(key, [])]
    d.pop("meta", None)
    return d


def _scene_nodes(b: _Builder, scene: SceneSpec, first: Episode, meshes: str) -> tuple[int, dict[str, int]]:
    """The static objects and the bodies of one scene; returns its root node and the body nodes by name."""
    simple = meshes == "simple"
    w, h = scene.arena.width, scene.arena.height
    children = [
        b.node("floor", b.mesh("floor", [(flat(rect_polygon((w / 2, h / 2), (w, h)), 0.0), FLOOR_COLOR, "floor")]))
    ]
    for i, z in enumerate(scene.floor.zones):
        c = np.mean(np.asarray(z.polygon, dtype=float), axis=0)
        mesh = b.mesh(z.name, [(flat(_local(z.polygon, c), ZONE_LIFT * (i + 1)), _zone_color(z.friction), "zone")])
        children.append(b.node(z.name, mesh, tuple(c)))
    for name, poly in arena_walls(scene):
        c = poly.mean(axis=0)
        children.append(
            b.node(name, b.mesh(name, [(prism(_local(poly, c), 0, WALL_HEIGHT), WALL_COLOR, "wall")]), tuple(c))
        )
    for ob in scene.obstacles:
        poly = obstacle_polygon(ob)
        c = poly.mean(axis=0)
        local = _local(poly, c)
        if simple:
            lo, hi = local.min(axis=0), local.max(axis=0)
            local = rect_polygon((lo + hi) / 2, hi - lo)
        mesh = b.mesh(ob.name, [(prism(local, 0, OBSTACLE_HEIGHT), ob.color, ob.tag)])
        children.append(b.node(ob.name, mesh, tuple(c)))
    for goal in scene.box_goals():
        box = scene.box(goal.box)
        angle = goal.angle if goal.angle is not None else 0.0
        mesh = b.mesh(f"goal_{box.name}", [(prism(rect_polygon((0, 0), box.size), 0, GOAL_HEIGHT), GOAL_COLOR, "goal")])
        children.append(b.node(f"goal_{box.name}", mesh, tuple(goal.position), angle))
    bodies = {}
    agents, boxes = {a.name: a for a in scene.agents}, {x.name: x for x in scene.boxes}
    for k, name in enumerate(first.bodies):
        x, y, theta = first.pose[0, k]
        if name in agents:
            r = agents[name].radius
            body = prism(circle((0, 0), r, 8 if simple else 32), 0, AGENT_HEIGHT)
            marker = prism(agent_marker(r), AGENT_HEIGHT, AGENT_HEIGHT + 0.02)
            mesh = b.mesh(name, [(body, agents[name].color, "agent"), (marker, MARKER_COLOR, "marker")])
        elif name in boxes:
            mesh = b.mesh(
                name, [(prism(rect_polygon((0, 0), boxes[name].size), 0, BOX_HEIGHT), boxes[name].color, "box")]
            )
        else:
            mesh = None
        bodies[name] = b.node(name, mesh, (x, y), theta)
    root = b.node(scene.name, children=children + list(bodies.values()))
    return root, bodies


def _zone_color(friction: float) -> tuple[int, int, int]:
    from boxpush2d.render.frames import friction_shade

    return tuple(int(c) for c in friction_shade(friction))


def _animation(b: _Builder, i: int, ep: Episode, bodies: dict[str, int], fps: float | None, extras: dict) -> None:
    t, pose = keyframes(ep, fps)
    times = b.accessor(t.astype(np.float32), g.SCALAR, bounds=True)
    samplers, channels = [], []
    for k, name in enumerate(ep.bodies):
        xyz = np.c_[pose[:, k, :2], np.zeros(len(t))]
        for path, values, kind in (("translation", world_to_gltf(xyz), g.VEC3),
                                   ("rotation", heading_quaternion(pose[:, k, 2]), g.VEC4)):  # fmt: skip
            samplers.append(
                g.AnimationSampler(
                    input=times, output=b.accessor(values.astype(np.float32), kind), interpolation="LINEAR"
                )
            )
            channels.append(
                g.AnimationChannel(
                    sampler=len(samplers) - 1, target=g.AnimationChannelTarget(node=bodies[name], path=path)
                )
            )
    # what a character rig picks its clips by, per keyframe (see export.keyframes.RIG_COLUMNS)
    rig = {"agent": ep.agent, "t": t.tolist(), **rig_labels(ep, t, pose)} if ep.agent in ep.bodies else {}
    extras = {**extras, "rig": rig}
    b.gltf.animations.append(g.Animation(name=f"episode {i}", samplers=samplers, channels=channels, extras=extras))


def export_gltf(
    episodes: dict[int, Episode],
    path: str | os.PathLike,
    fps: float | None = None,
    meshes: str = "boxes",
    source: str = "",
) -> Path:
    """Write `episodes` (index -> Episode) as one .glb; see the module docstring for axes and names."""
    if meshes not in MESH_STYLES:
        raise BoxPushError(f"--meshes '{meshes}': expected one of {', '.join(MESH_STYLES)}")
    if not episodes:
        raise BoxPushError(f"{source or 'input'}: no episodes to export")
    check_fps(fps)
    b = _Builder()
    layouts: list[tuple[dict, int, dict[str, int]]] = []
    for i, ep in episodes.items():
        layout = _static_layout(ep.scene)
        index = next((k for k, (lay, _, _) in enumerate(layouts) if lay == layout), None)
        if index is None:
            root, bodies = _scene_nodes(b, ep.scene, ep, meshes)
            b.gltf.scenes.append(g.Scene(name=ep.scene.name, nodes=[root]))
            layouts.append((layout, root, bodies))
            index = len(layouts) - 1
        _animation(b, i, ep, layouts[index][2], fps, {**episode_summary(i, ep), "scene_index": index})
    b.gltf.scene = 0
    b.gltf.extras = {
        "boxpush2d": {
            "source": source,
            "units": "m",
            "axes": "glTF (X, Y, Z) = world (x, height, -y); headings turn about +Y",
            "keyframes": "decision rate (every recorded state)" if fps is None else f"{fps:g} per second",
            "meshes": meshes,
            "heights": {"wall": WALL_HEIGHT, "obstacle": OBSTACLE_HEIGHT, "box": BOX_HEIGHT, "agent": AGENT_HEIGHT},
        }
    }
    return b.save(Path(path))
