"""An egocentric top-down camera: the ground around an agent as an image, for many worlds at once.

The camera sees a `fov` metres wide patch of the scene centred on its owner, `size` = (width,
height) pixels of fov / width metres each. With `rotate` the image turns with the owner (its
heading points up, row 0 is ahead); without it world +y is up, as in the frame renderer.
Channels are either one per tag in `tags` (a semantic occupancy image: 255 where a shape of
that tag covers the pixel's centre, else 0) or RGB in the frame renderer's palette
(boxpush2d.render.frames): the floor shaded by friction, zones, walls, the goal, targets,
obstacles, boxes and agents in the order that renderer paints them. Shapes are filled; the
renderer's outlines and heading arrows are left out at camera resolution.

What is drawn is the scene's own data, as the physics world is built from it: the four wall
rectangles, obstacles, the goal's sensor shape (a disc of the position tolerance for
`box_pose` and `agent_reach`, the region for `box_in_region`; `box_outside_circle` has none),
the target, boxes as rectangles and agents as discs at their poses. A pixel belongs to a shape
when its centre lies inside it (even-odd rule), so a shape's pixels are those of the analytic
geometry sampled at the pixel centres.

`CameraBatch` holds the shapes of N worlds as padded arrays (loaded once per scene) and
`render` rasterises every world's image in one compiled call (numba): a scanline fill per
polygon, a chord per row for each disc, into an (N, C, H, W) uint8 array (channels first, as
stable-baselines3's CnnPolicy and MultiInputPolicy take them).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Annotated, Literal

import numpy as np
from numba import njit
from pydantic import Field, model_validator

from boxpush2d.config import Closed

KIND_POLY, KIND_CIRCLE = 1, 2
BACKGROUND = 255  # RGB outside the arena's walls: the frame renderer's white canvas


class CameraConfig(Closed):
    """`sensors: {camera: {...}}` of an env (see the module docstring)."""

    size: tuple[Annotated[int, Field(ge=8, le=512)], Annotated[int, Field(ge=8, le=512)]] = (64, 64)  # [px] w, h
    fov: Annotated[float, Field(gt=0)] = 10.0  # [m] width of the ground patch seen
    rotate: bool = True  # True: the owner's heading points up; False: world +y up
    channels: Literal["tags", "rgb"] = "tags"
    tags: tuple[str, ...] = ("obstacle", "wall", "box", "goal")  # one channel each when channels == "tags"

    @model_validator(mode="after")
    def _tags(self) -> CameraConfig:
        if self.channels == "tags" and not self.tags:
            raise ValueError("tags: a semantic camera needs at least one tag")
        if len(set(self.tags)) != len(self.tags):
            raise ValueError(f"tags has duplicates: {list(self.tags)}")
        return self

    @property
    def n_channels(self) -> int:
        return 3 if self.channels == "rgb" else len(self.tags)

    @property
    def shape(self) -> tuple[int, int, int]:
        """(channels, height, width) of one image."""
        return (self.n_channels, self.size[1], self.size[0])

    @property
    def pixel(self) -> float:
        """[m] side of one pixel."""
        return self.fov / self.size[0]


# --------------------------------------------------------------------------------------------
# Kernel
# --------------------------------------------------------------------------------------------
@njit(cache=True, inline="always")
def _paint(out, e, r, c0, c1, rgb, chan, color):
    if rgb:
        for c in range(c0, c1):
            out[e, 0, r, c] = color[0]
            out[e, 1, r, c] = color[1]
            out[e, 2, r, c] = color[2]
    else:
        for c in range(c0, c1):
            out[e, chan, r, c] = 255


@njit(cache=True)
def rasterise(idx, state, owner_row, kind, body, verts, nv, radius, chan, color, count, pixel, rotate, rgb, out):
    """Draw world e = idx[k]'s shapes (in order) around its owner state[e, owner_row[e]] into out[e].

    Shape s of world e is a polygon (verts[e, s, :nv]) or a disc (centre verts[e, s, 0], radius)
    in the frame of body row body[e, s] of `state` (x, y, angle, ...), or in the world's frame
    when body[e, s] < 0. chan[e, s]: its channel in a semantic image (-1: not drawn); color: RGB.
    """
    h = out.shape[2]
    w = out.shape[3]
    xs = np.empty(verts.shape[2] + 1)
    px = np.empty((verts.shape[2], 2))
    for k in range(idx.shape[0]):
        e = idx[k]
        if rgb:
            out[e] = 255
        else:
            out[e] = 0
        o = owner_row[e]
        ax = state[e, o, 0]
        ay = state[e, o, 1]
        if rotate:  # image up = heading, image right = heading turned -90 degrees
            ux = math.cos(state[e, o, 2])
            uy = math.sin(state[e, o, 2])
        else:
            ux = 0.0
            uy = 1.0
        rx = uy
        ry = -ux
        for s in range(count[e]):
            ch = chan[e, s]
            if not rgb and ch < 0:
                continue
            b = body[e, s]
            if b >= 0:
                bx = state[e, b, 0]
                by = state[e, b, 1]
                bc = math.cos(state[e, b, 2])
                bs = math.sin(state[e, b, 2])
            else:
                bx = 0.0
                by = 0.0
                bc = 1.0
                bs = 0.0
            m = nv[e, s] if kind[e, s] == KIND_POLY else 1
            for i in range(m):  # world frame, then pixel coordinates (column, row; rows grow down)
                lx = verts[e, s, i, 0]
                ly = verts[e, s, i, 1]
                dx = bc * lx - bs * ly + bx - ax
                dy = bs * lx + bc * ly + by - ay
                px[i, 0] = (dx * rx + dy * ry) / pixel + 0.5 * w
                px[i, 1] = 0.5 * h - (dx * ux + dy * uy) / pixel
            if kind[e, s] == KIND_CIRCLE:
                cx = px[0, 0]
                cy = px[0, 1]
                rad = radius[e, s] / pixel
                r0 = max(0, int(math.floor(cy - rad)))
                r1 = min(h - 1, int(math.ceil(cy + rad)))
                for r in range(r0, r1 + 1):
                    dy = r + 0.5 - cy
                    q = rad * rad - dy * dy
                    if q <= 0.0:
                        continue
                    half = math.sqrt(q)
                    # columns whose centre c + 0.5 lies strictly within the chord
                    c0 = max(0, int(math.floor(cx - half - 0.5)) + 1)
                    c1 = min(w, int(math.ceil(cx + half - 0.5)))
                    _paint(out, e, r, c0, c1, rgb, ch, color[e, s])
                continue
            lo = np.inf
            hi = -np.inf
            for i in range(m):
                lo = min(lo, px[i, 1])
                hi = max(hi, px[i, 1])
            r0 = max(0, int(math.floor(lo)))
            r1 = min(h - 1, int(math.ceil(hi)))
            for r in range(r0, r1 + 1):
                yc = r + 0.5
                n = 0
                for i in range(m):  # crossings of the row's centre line, half-open in y
                    j = i + 1 if i + 1 < m else 0
                    y1 = px[i, 1]
                    y2 = px[j, 1]
                    if (y1 > yc) != (y2 > yc):
                        x = px[i, 0] + (yc - y1) * (px[j, 0] - px[i, 0]) / (y2 - y1)
                        t = n  # insertion sort: a handful of crossings
                        while t > 0 and xs[t - 1] > x:
                            xs[t] = xs[t - 1]
                            t -= 1
                        xs[t] = x
                        n += 1
                for p in range(0, n - 1, 2):  # centres with xs[p] <= c + 0.5 < xs[p + 1]
                    c0 = max(0, int(math.ceil(xs[p] - 0.5)))
                    c1 = min(w, int(math.ceil(xs[p + 1] - 0.5)))
                    _paint(out, e, r, c0, c1, rgb, ch, color[e, s])


# --------------------------------------------------------------------------------------------
# The shapes of a scene
# --------------------------------------------------------------------------------------------
def scene_shapes(spec, names: Sequence[str]) -> list[tuple[int, int, np.ndarray, float, str | None, tuple]]:
    """(kind, body row in `names` or -1, vertices (a disc: its centre), radius, tag, RGB) of every
    shape the camera draws, in the frame renderer's painting order."""
    from boxpush2d.render.frames import GOAL, REGION, TARGET, WALL, friction_shade
    from boxpush2d.scenes.geometry import obstacle_polygon, rect_polygon, target_polygon
    from boxpush2d.scenes.goals import Disc, Region

    out = []

    def poly(pts, tag, color, row=-1):
        out.append((KIND_POLY, row, np.asarray(pts, dtype=float), 0.0, tag, tuple(color)))

    w, h, t = spec.arena.width, spec.arena.height, spec.arena.wall_thickness
    for x0, y0, x1, y1 in ((-t, -t, w + t, 0.0), (-t, h, w + t, h + t), (-t, 0.0, 0.0, h), (w, 0.0, w + t, h)):
        poly([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], "wall", WALL)
    poly([(0, 0), (w, 0), (w, h), (0, h)], None, friction_shade(spec.floor.friction))
    for z in spec.floor.zones:
        poly(z.polygon, None, friction_shade(z.friction))
    g = spec.goal
    if g is not None:
        region, target = g.sensor_region(), g.target_square()
        if isinstance(region, Disc):
            out.append((KIND_CIRCLE, -1, np.array([region.center], dtype=float), region.radius, "goal", GOAL))
        elif isinstance(region, Region):
            poly(region.polygon, "goal", REGION)
        if target is not None:
            poly(target_polygon(target), target.tag, TARGET)
    for ob in spec.obstacles:
        poly(obstacle_polygon(ob), ob.tag, ob.color)
    for b in spec.boxes:
        poly(rect_polygon((0.0, 0.0), b.size), b.tag, b.color, names.index(b.name))
    for a in spec.agents:
        out.append((KIND_CIRCLE, names.index(a.name), np.zeros((1, 2)), a.radius, a.tag, a.color))
    return out


class CameraBatch:
    """The camera of one config in N worlds: `load(i, spec, names, owner)` once per scene, then
    `render(idx, state)` draws worlds idx from their body states (rows in `names` order) into
    `images` (N, C, H, W) uint8."""

    def __init__(self, num_envs: int, config: CameraConfig):
        self.n, self.config = num_envs, config
        self.images = np.zeros((num_envs, *config.shape), dtype=np.uint8)
        self.owner_row = np.zeros(num_envs, dtype=np.int64)
        self.count = np.zeros(num_envs, dtype=np.int64)
        self._alloc(16, 4)

    def _alloc(self, s_cap: int, v_cap: int) -> None:
        n, old = self.n, self.__dict__.get("kind")
        arrays = {
            "kind": np.zeros((n, s_cap), dtype=np.int64),
            "body": np.full((n, s_cap), -1, dtype=np.int64),
            "verts": np.zeros((n, s_cap, v_cap, 2)),
            "nv": np.zeros((n, s_cap), dtype=np.int64),
            "radius": np.zeros((n, s_cap)),
            "chan": np.full((n, s_cap), -1, dtype=np.int64),
            "color": np.zeros((n, s_cap, 3), dtype=np.uint8),
        }
        if old is not None:
            for name, new in arrays.items():
                cur = getattr(self, name)
                new[(slice(None), *(slice(0, d) for d in cur.shape[1:]))] = cur
        self.__dict__.update(arrays)

    def load(self, i: int, spec, names: Sequence[str], owner: str) -> None:
        names = list(names)
        shapes = scene_shapes(spec, names)
        v = max(len(s[2]) for s in shapes)
        if len(shapes) > self.kind.shape[1] or v > self.verts.shape[2]:
            self._alloc(max(len(shapes), 2 * self.kind.shape[1]), max(v, self.verts.shape[2]))
        tags = self.config.tags if self.config.channels == "tags" else ()
        self.verts[i] = 0.0
        for s, (kind, row, pts, radius, tag, color) in enumerate(shapes):
            self.kind[i, s], self.body[i, s], self.nv[i, s], self.radius[i, s] = kind, row, len(pts), radius
            self.verts[i, s, : len(pts)] = pts
            self.chan[i, s] = tags.index(tag) if tag in tags else -1
            self.color[i, s] = color
        self.count[i] = len(shapes)
        self.owner_row[i] = names.index(owner)

    def render(self, idx, state: np.ndarray) -> np.ndarray:
        """Draw worlds idx from state (N, bodies, >= 3: x, y, angle in each world's frame)."""
        idx = np.asarray(idx, dtype=np.int64).reshape(-1)
        c = self.config
        rasterise(idx, np.ascontiguousarray(state[..., :3], dtype=np.float64), self.owner_row, self.kind, self.body,
                  self.verts, self.nv, self.radius, self.chan, self.color, self.count, c.pixel, c.rotate,
                  c.channels == "rgb", self.images)  # fmt: skip
        return self.images


def camera_space(config: CameraConfig):
    from gymnasium import spaces

    return spaces.Box(0, 255, config.shape, dtype=np.uint8)


def pixel_centres(config: CameraConfig, pose: tuple[float, float, float]) -> np.ndarray:
    """(H, W, 2) world points of every pixel's centre for an owner at `pose`: the camera's
    geometry written out in numpy, for readers (and tests) that map pixels back to the world."""
    w, h = config.size
    cols = (np.arange(w) + 0.5 - 0.5 * w) * config.pixel
    rows = (0.5 * h - np.arange(h) - 0.5) * config.pixel
    right, up = np.meshgrid(cols, rows)
    a = pose[2] if config.rotate else math.pi / 2
    ux, uy = math.cos(a), math.sin(a)
    return np.stack([pose[0] + right * uy + up * ux, pose[1] - right * ux + up * uy], axis=-1)
