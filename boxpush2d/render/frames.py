"""Top-down frames drawn with OpenCV into RGB numpy arrays: one renderer for scenes, env frames
and videos. The world frame's +y points up on screen."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from boxpush2d.scenes.geometry import obstacle_polygon, rect_polygon, target_polygon
from boxpush2d.scenes.spec import SceneSpec

_SHIFT = 4
WALL = (60, 60, 60)
GOAL = (30, 160, 60)
TARGET = (240, 120, 30)
REGION = (200, 235, 200)  # a box_in_region goal's fill
RAY_COLORS = {
    None: (200, 200, 200),
    "obstacle": (220, 60, 60),
    "wall": (120, 60, 160),
    "box": (240, 160, 40),
}


@dataclass(frozen=True)
class View:
    """Maps world metres to pixels for an arena, fitted into `size` with a margin."""

    width: int
    height: int
    scale: float  # [px/m]
    ox: float
    oy: float

    @classmethod
    def fit(cls, spec: SceneSpec, size: tuple[int, int] = (512, 512), margin_px: int = 8) -> View:
        w, h = size
        aw, ah = spec.arena.width, spec.arena.height
        scale = min((w - 2 * margin_px) / aw, (h - 2 * margin_px) / ah)
        return cls(w, h, scale, (w - aw * scale) / 2, (h - ah * scale) / 2)

    def px(self, pts) -> np.ndarray:
        p = np.asarray(pts, dtype=float).reshape(-1, 2)
        x = self.ox + p[:, 0] * self.scale
        y = self.height - (self.oy + p[:, 1] * self.scale)
        return np.round(np.stack([x, y], axis=1) * (1 << _SHIFT)).astype(np.int32)

    def pt(self, p) -> tuple[int, int]:
        x = self.ox + p[0] * self.scale
        y = self.height - (self.oy + p[1] * self.scale)
        return (round(x), round(y))


def friction_shade(mu: float) -> tuple[int, int, int]:
    """Lighter floor for lower friction (mu in [0, 2])."""
    t = min(max(mu / 1.0, 0.0), 1.0)
    return (int(245 - 70 * t), int(240 - 60 * t), int(225 - 40 * t))


def _poly(img, view: View, poly, color, filled: bool = True, thickness: int = 1) -> None:
    pts = view.px(poly)
    if filled:
        cv2.fillPoly(img, [pts], color, lineType=cv2.LINE_AA, shift=_SHIFT)
    else:
        cv2.polylines(img, [pts], True, color, thickness, lineType=cv2.LINE_AA, shift=_SHIFT)


def _arrow(img, view: View, x, y, angle, length, color, thickness=2) -> None:
    a = view.pt((x, y))
    b = view.pt((x + length * math.cos(angle), y + length * math.sin(angle)))
    cv2.arrowedLine(img, a, b, color, thickness, line_type=cv2.LINE_AA, tipLength=0.3)


TRAIL_COLORS = {"agent": (40, 110, 220), "box": (200, 110, 30)}
HUD_INK = (20, 20, 20)


class FrameRenderer:
    """Draws frames of one scene; the static layer (floor, zones, goal, obstacles) is drawn once."""

    def __init__(self, spec: SceneSpec, size: tuple[int, int] = (512, 512)):
        self.spec = spec
        self.size = (int(size[0]), int(size[1]))
        self.view = View.fit(spec, self.size)
        self.background = self._static()

    def _static(self) -> np.ndarray:
        spec, view = self.spec, self.view
        img = np.full((self.size[1], self.size[0], 3), 255, dtype=np.uint8)
        w, h, t = spec.arena.width, spec.arena.height, spec.arena.wall_thickness
        _poly(img, view, [(-t, -t), (w + t, -t), (w + t, h + t), (-t, h + t)], WALL)
        _poly(img, view, [(0, 0), (w, 0), (w, h), (0, h)], friction_shade(spec.floor.friction))
        for z in spec.floor.zones:
            _poly(img, view, z.polygon, friction_shade(z.friction))
        if spec.goal is not None:
            _draw_goal(img, view, spec)
        for ob in spec.obstacles:
            _poly(img, view, obstacle_polygon(ob), ob.color)
        return img

    def draw(
        self,
        poses: Mapping[str, tuple[float, float, float]] | None = None,
        rays: Sequence[tuple[tuple[float, float], tuple[float, float], str | None]] = (),
        trails: Mapping[str, np.ndarray] | None = None,
        hud: Sequence[str] = (),
        title: str | None = None,
    ) -> np.ndarray:
        """A frame: bodies at `poses` (default: the scene's), rays as (start, end, tag hit) coloured
        by what they hit, `trails` as past (x, y) points per body name, and HUD text lines."""
        spec, view = self.spec, self.view
        img = self.background.copy()
        poses = poses or {}
        for name, pts in (trails or {}).items():
            if len(pts) > 1:
                kind = "agent" if any(a.name == name for a in spec.agents) else "box"
                cv2.polylines(img, [view.px(pts)], False, TRAIL_COLORS[kind], 1, cv2.LINE_AA, shift=_SHIFT)
        for start, end, tag in rays:
            color = RAY_COLORS.get(tag, (90, 160, 230))
            cv2.line(img, view.pt(start), view.pt(end), color, 1, lineType=cv2.LINE_AA)
        for b in spec.boxes:
            x, y, a = poses.get(b.name, (*b.position, b.angle))
            _poly(img, view, rect_polygon((x, y), b.size, a), b.color)
            _poly(img, view, rect_polygon((x, y), b.size, a), (80, 50, 20), filled=False)
            _arrow(img, view, x, y, a, 0.45 * b.size[0], (80, 50, 20))
        for ag in spec.agents:
            x, y, a = poses.get(ag.name, (*ag.position, ag.angle))
            r = max(2, round(ag.radius * view.scale))
            cv2.circle(img, view.pt((x, y)), r, ag.color, -1, lineType=cv2.LINE_AA)
            _arrow(img, view, x, y, a, ag.radius * 1.2, (255, 255, 255))
        lines = ([title] if title else []) + list(hud)
        if lines:
            _hud_panel(img, lines, scale=max(0.35, min(0.5, self.size[0] / 1000)))
        return img


def _hud_panel(img: np.ndarray, lines: Sequence[str], scale: float) -> None:
    """Text on a translucent white panel in the top-left corner, legible over any floor."""
    font = cv2.FONT_HERSHEY_SIMPLEX
    step = int(34 * scale)
    width = max(cv2.getTextSize(line, font, scale, 1)[0][0] for line in lines) + 12
    height = step * len(lines) + 6
    h, w = img.shape[:2]
    region = img[: min(height, h), : min(width, w)]
    region[:] = (0.35 * region + 0.65 * 255).astype(np.uint8)
    for k, line in enumerate(lines):
        cv2.putText(img, line, (6, step * (k + 1) - 2), font, scale, HUD_INK, 1, cv2.LINE_AA)


def render_scene(
    spec: SceneSpec,
    poses: Mapping[str, tuple[float, float, float]] | None = None,
    size: tuple[int, int] = (512, 512),
    rays: Sequence[tuple[tuple[float, float], tuple[float, float], str | None]] = (),
    title: str | None = None,
    trails: Mapping[str, np.ndarray] | None = None,
    hud: Sequence[str] = (),
) -> np.ndarray:
    """One frame of a scene (see FrameRenderer.draw); for many frames keep a FrameRenderer."""
    return FrameRenderer(spec, size).draw(poses, rays, trails, hud, title)


def _tolerance_circle(img, view: View, goal, thickness: int) -> None:
    radius = max(2, round(goal.tolerance.position * view.scale))
    cv2.circle(img, view.pt(goal.position), radius, GOAL, thickness, cv2.LINE_AA)


def _draw_goal(img, view: View, spec: SceneSpec) -> None:
    g = spec.goal
    if g.kind == "box_pose":
        box = spec.box(g.box)
        angle = g.angle if g.angle is not None else 0.0
        _tolerance_circle(img, view, g, 1)
        if g.angle is not None:
            _poly(
                img,
                view,
                rect_polygon(g.position, box.size, angle),
                GOAL,
                filled=False,
                thickness=2,
            )
            _arrow(img, view, *g.position, angle, 0.6 * box.size[0], GOAL)
    elif g.kind == "agent_reach":
        _tolerance_circle(img, view, g, 2)
    elif g.kind == "touch_target":
        _poly(img, view, target_polygon(g.target), TARGET)
    elif g.kind == "box_in_region":
        _poly(img, view, g.polygon, REGION)
        _poly(img, view, g.polygon, GOAL, filled=False, thickness=2)
    elif g.kind == "box_outside_circle":
        cv2.circle(img, view.pt(g.center), round(g.radius * view.scale), GOAL, 2, cv2.LINE_AA)


def sheet(images: Sequence[np.ndarray], cols: int = 4, pad: int = 4) -> np.ndarray:
    """Tile same-sized frames into one picture."""
    h, w = images[0].shape[:2]
    rows = math.ceil(len(images) / cols)
    out = np.full((rows * (h + pad) + pad, cols * (w + pad) + pad, 3), 255, dtype=np.uint8)
    for i, im in enumerate(images):
        r, c = divmod(i, cols)
        out[
            pad + r * (h + pad) : pad + r * (h + pad) + h,
            pad + c * (w + pad) : pad + c * (w + pad) + w,
        ] = im
    return out


def save_png(img: np.ndarray, path) -> None:
    from pathlib import Path

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    ok, buf = cv2.imencode(".png", cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    if not ok:
        raise OSError(f"could not encode PNG for {path}")
    tmp = Path(str(path) + ".tmp")
    tmp.write_bytes(buf.tobytes())
    tmp.replace(path)
