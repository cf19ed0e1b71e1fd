"""Top-down frames drawn with OpenCV into RGB numpy arrays: one renderer for scenes, env frames
and videos. The world frame's +y points up on screen.

Two looks: `debug` (rays coloured by what they hit, a HUD, trails, a title; the arena letterboxed into
the asked size) for studies, and `clean` (the arena with its walls filling a frame of its own aspect
ratio, no rays, no HUD, no title; trails, object names and a scale bar only when asked) for clips.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from boxpush2d.scenes.geometry import obstacle_polygon, rect_polygon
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
class Look:
    """What a frame shows besides the scene and its bodies."""

    name: str
    rays: bool
    hud: bool  # HUD lines and the title
    trails: bool
    names: bool = False  # object names on the objects
    scale_bar: bool = False
    whole: bool = False  # the frame takes the aspect ratio of the arena with its walls

    def but(self, **changes: bool | None) -> Look:
        """This look with the options that are not None changed."""
        from dataclasses import replace

        return replace(self, **{k: v for k, v in changes.items() if v is not None})


LOOKS = {
    "debug": Look("debug", rays=True, hud=True, trails=True),
    "clean": Look("clean", rays=False, hud=False, trails=False, whole=True),
}


def get_look(look: Look | str, option: str = "--look") -> Look:
    if isinstance(look, Look):
        return look
    if look not in LOOKS:
        from boxpush2d.errors import BoxPushError

        raise BoxPushError(f"{option} '{look}': expected one of {', '.join(LOOKS)}")
    return LOOKS[look]


@dataclass(frozen=True)
class View:
    """Maps world metres to pixels for an arena and its walls, fitted into `size`."""

    width: int
    height: int
    scale: float  # [px/m]
    ox: float
    oy: float

    @classmethod
    def fit(cls, spec: SceneSpec, size: tuple[int, int] = (512, 512), margin_px: int = 8) -> View:
        """The arena with its walls centred in a frame of exactly `size`, `margin_px` clear around it."""
        w, h = size
        t = spec.arena.wall_thickness
        aw, ah = spec.arena.width + 2 * t, spec.arena.height + 2 * t
        scale = min((w - 2 * margin_px) / aw, (h - 2 * margin_px) / ah)
        return cls(w, h, scale, (w - aw * scale) / 2 + t * scale, (h - ah * scale) / 2 + t * scale)

    @classmethod
    def whole(cls, spec: SceneSpec, size: tuple[int, int] = (512, 512)) -> View:
        """The largest frame within `size` of the arena-with-walls' aspect ratio (even sides, for H.264),
        the walls' outer edges on the frame's edges."""
        t = spec.arena.wall_thickness
        aw, ah = spec.arena.width + 2 * t, spec.arena.height + 2 * t
        s = min(size[0] / aw, size[1] / ah)

        def even(v: float, up: bool = False) -> int:
            return max(2, 2 * (round(v / 2) if up else int(v / 2)))

        by_width = (even(s * aw), even(even(s * aw) * ah / aw, up=True))
        by_height = (even(even(s * ah) * aw / ah, up=True), even(s * ah))
        fits = [(w, h) for w, h in (by_width, by_height) if w <= size[0] and h <= size[1]] or [by_height]

        def slack(wh: tuple[int, int]) -> float:  # [px] left blank beside the walls by rounding
            k = min(wh[0] / aw, wh[1] / ah)
            return max(wh[0] - k * aw, wh[1] - k * ah)

        w, h = min(fits, key=slack)
        scale = min(w / aw, h / ah)
        return cls(w, h, scale, (w - aw * scale) / 2 + t * scale, (h - ah * scale) / 2 + t * scale)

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
    """Draws frames of one scene in a look; the static layer (floor, zones, goals, obstacles, scale bar)
    is drawn once. `size` is the frame's size for the debug look and the box a clean frame fits in;
    `frame_size` is what comes out."""

    def __init__(self, spec: SceneSpec, size: tuple[int, int] = (512, 512), look: Look | str = "debug"):
        self.spec = spec
        self.size = (int(size[0]), int(size[1]))
        self.look = get_look(look)
        self.view = View.whole(spec, self.size) if self.look.whole else View.fit(spec, self.size)
        self.frame_size = (self.view.width, self.view.height)
        self.background = self._static()

    def _static(self) -> np.ndarray:
        spec, view = self.spec, self.view
        img = np.full((view.height, view.width, 3), 255, dtype=np.uint8)
        w, h, t = spec.arena.width, spec.arena.height, spec.arena.wall_thickness
        _poly(img, view, [(-t, -t), (w + t, -t), (w + t, h + t), (-t, h + t)], WALL)
        _poly(img, view, [(0, 0), (w, 0), (w, h), (0, h)], friction_shade(spec.floor.friction))
        for z in spec.floor.zones:
            _poly(img, view, z.polygon, friction_shade(z.friction))
        painter = _GoalPainter(img, view)
        # the goal, then the further box goals of `goals` (the animation delivers them in turn)
        for g in ((spec.goal,) if spec.goal is not None else ()) + spec.goals:
            g.draw(painter, spec)
        for ob in spec.obstacles:
            _poly(img, view, obstacle_polygon(ob), ob.color)
        if self.look.scale_bar:
            _scale_bar(img, view, spec)
        return img

    def _labels(self, img: np.ndarray, poses: Mapping[str, tuple[float, float, float]]) -> None:
        spec = self.spec
        for z in spec.floor.zones:  # in the zone's upper-left corner, clear of what stands on it
            poly = np.asarray(z.polygon, dtype=float)
            x0, y1 = poly[:, 0].min(), poly[:, 1].max()
            _label(img, self.view.pt((x0, y1)), z.name, _font_scale(self.view), anchor="top-left")
        where = [(ob.name, np.mean(obstacle_polygon(ob), axis=0)) for ob in spec.obstacles]
        for body in (*spec.boxes, *spec.agents):
            x, y, _ = poses.get(body.name, (*body.position, body.angle))
            offset = body.radius + 0.25 if body in spec.agents else 0.0  # beside the agent, on the box
            where.append((body.name, np.array([x, y + offset])))
        for name, centre in where:
            _label(img, self.view.pt(centre), name, _font_scale(self.view))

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
        spec, view, look = self.spec, self.view, self.look
        img = self.background.copy()
        poses = poses or {}
        rays = rays if look.rays else ()
        trails = trails if look.trails else None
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
            if look.hud:  # the debug look marks the box's heading
                _arrow(img, view, x, y, a, 0.45 * b.size[0], (80, 50, 20))
        for ag in spec.agents:
            x, y, a = poses.get(ag.name, (*ag.position, ag.angle))
            r = max(2, round(ag.radius * view.scale))
            cv2.circle(img, view.pt((x, y)), r, ag.color, -1, lineType=cv2.LINE_AA)
            _arrow(img, view, x, y, a, ag.radius * 1.2, (255, 255, 255))
        if look.names:
            self._labels(img, poses)
        lines = ([title] if title else []) + list(hud) if look.hud else []
        if lines:
            _hud_panel(img, lines, scale=max(0.35, min(0.5, self.size[0] / 1000)))
        return img


def _font_scale(view: View) -> float:
    return max(0.33, min(0.6, max(view.width, view.height) / 1300))


def _label(img: np.ndarray, at: tuple[int, int], text: str, scale: float, anchor: str = "centre") -> None:
    """Text centred on a point (or with its top-left corner just inside it), dark on a translucent light
    backing so it reads on any floor or object."""
    font = cv2.FONT_HERSHEY_SIMPLEX
    (tw, th), base = cv2.getTextSize(text, font, scale, 1)
    if anchor == "centre":
        x, y = int(at[0] - tw / 2), int(at[1] + th / 2)
    else:
        x, y = at[0] + 3, at[1] + th + 3
    h, w = img.shape[:2]
    x0, y0, x1, y1 = max(x - 2, 0), max(y - th - 2, 0), min(x + tw + 2, w), min(y + base, h)
    if x1 > x0 and y1 > y0:
        region = img[y0:y1, x0:x1]
        region[:] = (0.35 * region + 0.65 * 255).astype(np.uint8)
    cv2.putText(img, text, (x, y), font, scale, HUD_INK, 1, cv2.LINE_AA)


def nice_length(span: float) -> float:
    """The largest 1, 2 or 5 times a power of ten that is at most `span` [m]."""
    exp = math.floor(math.log10(span))
    return max(m * 10.0**exp for m in (1, 2, 5) if m * 10.0**exp <= span)


def _scale_bar(img: np.ndarray, view: View, spec: SceneSpec) -> None:
    """A bar of a round length (about a fifth of the arena's width) in the arena's lower-right corner
    (agents mostly start lower left)."""
    length = nice_length(spec.arena.width / 5)
    x0, y0 = 0.96 * spec.arena.width - length, 0.05 * spec.arena.height
    a, b = view.pt((x0, y0)), view.pt((x0 + length, y0))
    tick = max(3, round(0.01 * view.width))
    cv2.line(img, a, b, HUD_INK, 2, cv2.LINE_AA)
    for p in (a, b):
        cv2.line(img, (p[0], p[1] - tick), (p[0], p[1] + tick), HUD_INK, 2, cv2.LINE_AA)
    _label(img, ((a[0] + b[0]) // 2, a[1] - 2 * tick), f"{length:g} m", _font_scale(view))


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
    look: Look | str = "debug",
) -> np.ndarray:
    """One frame of a scene (see FrameRenderer.draw); for many frames keep a FrameRenderer."""
    return FrameRenderer(spec, size, look).draw(poses, rays, trails, hud, title)


class _GoalPainter:
    """The goal marks (scenes.goals.GoalCanvas) drawn into a frame."""

    def __init__(self, img: np.ndarray, view: View):
        self.img, self.view = img, view

    def tolerance(self, center, radius: float, bold: bool) -> None:
        # a tolerance wider than the frame is drawn as a circle just past it (cv2 takes C ints only)
        px = max(2, min(round(radius * self.view.scale), 4 * max(self.img.shape[:2])))
        cv2.circle(self.img, self.view.pt(center), px, GOAL, 2 if bold else 1, cv2.LINE_AA)

    def pose(self, outline: np.ndarray, position, angle: float, arrow: float) -> None:
        _poly(self.img, self.view, outline, GOAL, filled=False, thickness=2)
        _arrow(self.img, self.view, *position, angle, arrow, GOAL)

    def target(self, polygon: np.ndarray) -> None:
        _poly(self.img, self.view, polygon, TARGET)

    def region(self, polygon) -> None:
        _poly(self.img, self.view, polygon, REGION)
        _poly(self.img, self.view, polygon, GOAL, filled=False, thickness=2)

    def circle(self, center, radius: float) -> None:
        cv2.circle(self.img, self.view.pt(center), round(radius * self.view.scale), GOAL, 2, cv2.LINE_AA)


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
    from boxpush2d.files import write_bytes_atomic

    ok, buf = cv2.imencode(".png", cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    if not ok:
        raise OSError(f"could not encode PNG for {path}")
    write_bytes_atomic(path, buf.tobytes())
