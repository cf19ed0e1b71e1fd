"""The browser trajectory viewer (viser): the 2D world extruded into 3D, played back in a browser.

`serve` starts a live viewer (episode and run dropdowns, timestep slider, play/pause, speed, toggles
for rays, trails and every episode's paths, a plot of the reward terms); `export_html` writes one
self-contained HTML file that plays every episode offline; `view_main` is the CLI entry point.

INPUT is a trajectory file, a run directory (its `trajectories.npz`) or a study directory (any
folder holding run directories: the viewer offers a run dropdown). World x, y [m] map to viser's
x, y; z is up and only for looks (the heights below).
"""

from __future__ import annotations

import contextlib
import io
import math
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import viser

from boxpush2d.episodes import TRAJECTORY_FILE, Episode, load_trajectory
from boxpush2d.errors import BoxPushError
from boxpush2d.render.frames import GOAL, RAY_COLORS, TARGET, WALL, friction_shade
from boxpush2d.render.meshes import (
    AGENT_HEIGHT,
    BOX_HEIGHT,
    OBSTACLE_HEIGHT,
    TARGET_HEIGHT,
    WALL_HEIGHT,
    agent_marker,
    arena_walls,
    circle,
    flat,
    prism,
)
from boxpush2d.scenes.geometry import ccw, obstacle_polygon, rect_polygon
from boxpush2d.scenes.spec import SceneSpec

PATH_Z = 0.04  # [m] lines drawn on the floor sit just above the zones
LINE_PX = 2.5  # screen pixels
CAMERA_FOV = 40.0  # [deg] vertical; narrow, so the top-down view is nearly orthographic
HEADING = (250, 250, 250)
PATH_COLORS = {"agent": (40, 110, 220), "box": (200, 90, 20)}
OVERLAY_COLORS = {"agent": (130, 170, 235), "box": (235, 165, 110)}  # paler: the current one stands out


class ViewerError(BoxPushError):
    """An input the viewer cannot show: no trajectory file there, or one without episodes."""


@contextlib.contextmanager
def _quiet():
    """viser prints a banner and 'Server stopped' whatever `verbose` says; we print our own URL."""
    with contextlib.redirect_stdout(io.StringIO()):
        yield


# --- inputs ------------------------------------------------------------------------------------
def find_runs(input_path: str | Path) -> dict[str, Path]:
    """Trajectory files by label: one for a file or a run directory, one per run for a study."""
    p = Path(input_path)
    if not p.exists():
        raise ViewerError(f"{p}: no such file or directory")
    if p.is_file():
        return {p.stem: p}
    if (p / TRAJECTORY_FILE).is_file():
        return {p.name: p / TRAJECTORY_FILE}
    runs = sorted(p.rglob(TRAJECTORY_FILE))
    if not runs:
        raise ViewerError(
            f"{p}: holds no {TRAJECTORY_FILE}; give a trajectory file (.npz), a run directory "
            "or a study directory of run directories"
        )
    names = _study_labels(p)
    return {names.get(f.parent.name, str(f.parent.relative_to(p))): f for f in runs}


def _study_labels(study_dir: Path) -> dict[str, str]:
    """Run id -> 'variant / seed N' from a study's results store, when there is one."""
    db = study_dir / "results.sqlite"
    if not db.is_file():
        return {}
    import sqlite3

    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        return {
            rid: f"{variant} / seed {seed}" for rid, variant, seed in con.execute("SELECT id, variant, seed FROM runs")
        }
    except sqlite3.Error:
        return {}
    finally:
        con.close()


def load_episodes(path: Path) -> list[Episode]:
    episodes, _ = load_trajectory(path)  # TrajectoryError (a BoxPushError) names the fault
    if not episodes:
        raise ViewerError(f"{path}: the trajectory file holds no episodes")
    return episodes


def episode_label(i: int, ep: Episode) -> str:
    outcome = "success" if ep.succeeded else "fail"
    ret = float(ep.meta.get("return", ep.reward.sum()))
    return f"{i}: seed {ep.seed} · {outcome} · return {ret:.2f} · {ep.steps} steps"


def loop_segments(poly, z: float) -> np.ndarray:
    """(n, 2, 3) segments of a closed outline."""
    p = np.asarray(poly, dtype=np.float32)
    a = np.c_[p, np.full(len(p), z)]
    return np.stack([a, np.roll(a, -1, axis=0)], axis=1)


def path_segments(xy: np.ndarray, z: float) -> np.ndarray:
    """(n-1, 2, 3) segments along a path of (n, 2) points."""
    a = np.c_[xy, np.full(len(xy), z)].astype(np.float32)
    return np.stack([a[:-1], a[1:]], axis=1)


def yaw(angle: float) -> tuple[float, float, float, float]:
    """The wxyz quaternion of a turn about +z."""
    return (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))


def ray_segments(ep: Episode, t: int) -> tuple[np.ndarray, np.ndarray]:
    """The agent's rays at state t as (R, 2, 3) segments and (R, 2, 3) colours by the tag hit."""
    start, end, tags = ep.ray_segments(t)
    z = np.full(len(start), 0.5 * AGENT_HEIGHT)
    seg = np.stack([np.c_[start, z], np.c_[end, z]], axis=1)
    rgb = np.array([RAY_COLORS.get(tag, (90, 160, 230)) for tag in tags], dtype=np.uint8)
    return seg.astype(np.float32), np.repeat(rgb[:, None, :], 2, axis=1)


def paths(ep: Episode, kind: str, t: int | None = None, z: float = PATH_Z) -> np.ndarray:
    """Segments of the paths of every agent (kind "agent") or box (kind "box") up to state t."""
    objs = ep.scene.agents if kind == "agent" else ep.scene.boxes
    segs = [path_segments(ep.path(o.name)[: None if t is None else t + 1, :2], z) for o in objs if o.name in ep.bodies]
    segs = [s for s in segs if len(s)]
    return np.concatenate(segs) if segs else np.zeros((1, 2, 3), np.float32)  # viser needs >= 1


def decision_period(ep: Episode) -> float:
    return float(np.mean(np.diff(ep.time))) if len(ep.time) > 1 else 0.1  # [s]


# --- drawing into a viser scene ------------------------------------------------------------------
class SceneDrawer:
    """Draws one episode's scene and bodies into a viser scene and moves them to state t."""

    def __init__(self, server: viser.ViserServer):
        self.server = server
        self.scene = server.scene
        self.ep: Episode | None = None
        self._roots: list[viser.FrameHandle] = []
        self.bodies: dict[str, viser.FrameHandle] = {}
        self.trails: dict[str, viser.LineSegmentsHandle] = {}
        self._rays: viser.LineSegmentsHandle | None = None

    def _lines(self, name: str, segments: np.ndarray, color, **kw):
        return self.scene.add_line_segments(name, segments, color, thickness=LINE_PX, thickness_units="screen", **kw)

    def _mesh(self, name: str, mesh: tuple[np.ndarray, np.ndarray], color, **kw):
        v, f = mesh
        return self.scene.add_mesh_simple(name, v, f, color=color, **kw)

    def _camera(self, spec: SceneSpec) -> None:
        """Top-down onto the arena's centre, far enough to see it and its walls."""
        w, h, t = spec.arena.width, spec.arena.height, spec.arena.wall_thickness
        cam = self.server.initial_camera
        cam.fov = math.radians(CAMERA_FOV)  # sent explicitly: the client has its own default
        cam.look_at = (w / 2, h / 2, 0.0)
        dist = 0.55 * (max(w, h) + 2 * t) / math.tan(0.5 * cam.fov) + WALL_HEIGHT
        # Straight overhead is degenerate for orbit controls; a hair south keeps +y up on screen.
        cam.position = (w / 2, h / 2 - 1e-3 * h, dist)
        cam.up = (0.0, 0.0, 1.0)

    def draw(self, ep: Episode) -> None:
        """Replace the scene with this episode's: floor, walls, obstacles, goal and bodies."""
        for root in self._roots:
            root.remove()  # and with it every node below
        self._roots = [self.scene.add_frame(n, show_axes=False) for n in ("/scene", "/bodies")]
        self.ep, self._rays = ep, None
        spec = ep.scene
        w, h = spec.arena.width, spec.arena.height
        self._camera(spec)

        floor = rect_polygon((w / 2, h / 2), (w, h))
        self._mesh("/scene/floor", flat(floor, 0.0), friction_shade(spec.floor.friction))
        for i, z in enumerate(spec.floor.zones):  # later zones lie over earlier ones
            self._mesh(f"/scene/zones/{i}", flat(z.polygon, 0.002 * (i + 1)), friction_shade(z.friction))
        for i, (_, poly) in enumerate(arena_walls(spec)):
            self._mesh(f"/scene/walls/{i}", prism(poly, 0, WALL_HEIGHT), WALL, flat_shading=True)
        for ob in spec.obstacles:
            mesh = prism(obstacle_polygon(ob), 0, OBSTACLE_HEIGHT)
            self._mesh(f"/scene/obstacles/{ob.name}", mesh, ob.color, flat_shading=True)
        self._draw_goal(spec)
        self.bodies = {}
        for name in ep.bodies:
            self._draw_body(spec, name)
        self.trails = {
            kind: self._lines(f"/scene/path/{kind}", paths(ep, kind), PATH_COLORS[kind], visible=False)
            for kind in ("agent", "box")
        }

    def _draw_goal(self, spec: SceneSpec) -> None:
        if spec.goal is not None:
            spec.goal.draw(_GoalMarks(self), spec)

    def _draw_body(self, spec: SceneSpec, name: str) -> None:
        frame = self.scene.add_frame(f"/bodies/{name}", show_axes=False)
        self.bodies[name] = frame
        agents = {a.name: a for a in spec.agents}
        boxes = {b.name: b for b in spec.boxes}
        if name in agents:
            ag = agents[name]
            self._mesh(f"/bodies/{name}/body", prism(circle((0, 0), ag.radius, 32), 0, AGENT_HEIGHT), ag.color)
            mark = agent_marker(ag.radius)
            self._mesh(f"/bodies/{name}/heading", flat(mark, AGENT_HEIGHT + 0.01), HEADING)
        elif name in boxes:
            b = boxes[name]
            mesh = prism(rect_polygon((0, 0), b.size), 0, BOX_HEIGHT)
            self._mesh(f"/bodies/{name}/body", mesh, b.color, flat_shading=True)
            arrow = np.array([[[0, 0, BOX_HEIGHT + 0.01], [0.45 * b.size[0], 0, BOX_HEIGHT + 0.01]]], np.float32)
            self._lines(f"/bodies/{name}/heading", arrow, (80, 50, 20))

    def pose(self, t: int) -> None:
        """Move every body to its pose at state t."""
        for k, name in enumerate(self.ep.bodies):
            x, y, a = self.ep.pose[t, k]
            self.bodies[name].position = (float(x), float(y), 0.0)
            self.bodies[name].wxyz = yaw(float(a))

    def rays(self, t: int, visible: bool = True) -> None:
        """Show the agent's rays at state t, coloured by what each hit."""
        if not self.ep.has_rays:
            return
        seg, rgb = ray_segments(self.ep, t)
        if self._rays is None:
            self._rays = self._lines("/scene/rays", seg, rgb)
        self._rays.points, self._rays.colors, self._rays.visible = seg, rgb, visible


class _GoalMarks:
    """The goal marks (scenes.goals.GoalCanvas) as scene nodes of a SceneDrawer."""

    def __init__(self, drawer: SceneDrawer):
        self.drawer = drawer

    def tolerance(self, center, radius: float, bold: bool) -> None:
        self.drawer._lines("/scene/goal/tolerance", loop_segments(circle(center, radius), PATH_Z), GOAL)

    def pose(self, outline: np.ndarray, position, angle: float, arrow: float) -> None:
        z = PATH_Z
        self.drawer._mesh("/scene/goal/ghost", prism(outline, 0, 0.3 * BOX_HEIGHT), GOAL, opacity=0.25)
        tip = np.array(position) + arrow * np.array([math.cos(angle), math.sin(angle)])
        shaft = np.array([[[*position, z], [*tip, z]]], dtype=np.float32)
        self.drawer._lines("/scene/goal/outline", np.concatenate([loop_segments(outline, z), shaft]), GOAL)

    def target(self, polygon: np.ndarray) -> None:
        self.drawer._mesh("/scene/goal/target", prism(polygon, 0, TARGET_HEIGHT), TARGET)

    def region(self, polygon) -> None:
        self.drawer._mesh("/scene/goal/region", flat(polygon, 0.02), (200, 235, 200))
        self.drawer._lines("/scene/goal/outline", loop_segments(ccw(polygon), PATH_Z), GOAL)

    def circle(self, center, radius: float) -> None:
        self.drawer._lines("/scene/goal/circle", loop_segments(circle(center, radius), PATH_Z), GOAL)


# --- the live viewer ------------------------------------------------------------------------------
@dataclass
class ViewerHandle:
    """A running viewer. `stop()` ends its player thread and its server."""

    server: viser.ViserServer
    url: str
    episode: viser.GuiDropdownHandle
    timestep: viser.GuiSliderHandle
    play: viser.GuiButtonHandle
    run: viser.GuiDropdownHandle | None = None
    _stop: threading.Event = field(default_factory=threading.Event)

    @property
    def port(self) -> int:
        return self.server.get_port()

    def stop(self) -> None:
        self._stop.set()
        with _quiet():
            self.server.stop()

    def __enter__(self) -> ViewerHandle:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


def _url(host: str, port: int) -> str:
    shown = "127.0.0.1" if host in ("0.0.0.0", "::", "") else host  # a wildcard is no address to open
    return f"http://{shown}:{port}"


class _Live:
    """The live viewer's GUI and its state; callbacks come from viser's threads, hence the lock."""

    def __init__(self, server: viser.ViserServer, runs: dict[str, Path]):
        self.server, self.runs = server, runs
        self.lock = threading.RLock()
        self.drawer = SceneDrawer(server)
        self.episodes: list[Episode] = []
        self.labels: dict[str, int] = {}
        self.playing = False
        gui = server.gui
        self.run = gui.add_dropdown("Run", tuple(runs)) if len(runs) > 1 else None
        self.episode = gui.add_dropdown("Episode", ("-",))
        self.timestep = gui.add_slider("Timestep", 0, 1, 1, 0)
        self.play = gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
        self.speed = gui.add_slider("Speed ×", 0.25, 4.0, 0.25, 1.0)
        self.show_rays = gui.add_checkbox("Rays", True)
        self.show_trails = gui.add_checkbox("Trails", True)
        self.show_paths = gui.add_checkbox("All episodes' paths", False)
        self.info = gui.add_markdown("")
        self.plot = None

        if self.run is not None:
            self.run.on_update(lambda _: self._run_changed())
        self.episode.on_update(lambda _: self.select(self.episode.value))
        self.timestep.on_update(lambda _: self.show(int(self.timestep.value)))
        self.play.on_click(lambda _: self.toggle())
        self.show_rays.on_update(lambda _: self.show(int(self.timestep.value)))
        self.show_trails.on_update(lambda _: self.show(int(self.timestep.value)))
        self.show_paths.on_update(lambda _: self._paths_visible())

    def _run_changed(self) -> None:
        try:
            self.load_run(self.run.value)
        except BoxPushError as err:  # a broken run in a study: say so, keep the viewer up
            self.info.content = f"**Cannot show {self.run.value}:** {err}"

    def load_run(self, label: str, episodes: list[Episode] | None = None) -> None:
        episodes = episodes or load_episodes(self.runs[label])
        with self.lock:
            self.episodes = episodes
            labels = {episode_label(i, ep): i for i, ep in enumerate(episodes)}
            # Every episode's paths at once: the trajectory distributions of the physics-aware study.
            self.overlay = [
                self.server.scene.add_line_segments(
                    f"/overlay/{kind}",
                    np.concatenate([paths(ep, kind, z=0.5 * PATH_Z) for ep in episodes]),
                    OVERLAY_COLORS[kind],
                    thickness=1.5,
                    thickness_units="screen",
                    visible=self.show_paths.value,
                )
                for kind in ("agent", "box")
            ]
            first = next(iter(labels))
            self.labels = {}  # the dropdown's callbacks find nothing to draw: we draw once, below
            self.episode.options = tuple(labels)
            self.episode.value = first
            self.labels = labels
            self.select(first)

    def select(self, label: str) -> None:
        with self.lock:
            if label not in self.labels:
                return
            ep = self.episodes[self.labels[label]]
            self._set_playing(False)
            self.drawer.draw(ep)
            self.timestep.value = 0
            self.timestep.max = max(ep.steps, 1)
            self._plot(ep)
            self.show(0)

    def _plot(self, ep: Episode) -> None:
        x = np.arange(1, ep.steps + 1, dtype=float)
        data = (x, ep.reward, *(ep.term_values[:, k] for k in range(len(ep.terms))))
        palette = ("#222222", "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                   "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")  # fmt: skip
        series = [{"label": "step"}] + [
            {"label": name, "stroke": palette[i % len(palette)], "width": 2.0 if i == 0 else 1.2}
            for i, name in enumerate(["reward", *ep.terms])
        ]
        if self.plot is not None:
            self.plot.remove()
        self.plot = self.server.gui.add_uplot(
            data, tuple(series), title="Reward terms per decision",
            scales={"x": {"time": False, "auto": True}}, axes=({}, {"size": 56}), aspect=1.4,
        )  # fmt: skip

    def _paths_visible(self) -> None:
        for h in self.overlay:
            h.visible = self.show_paths.value

    def show(self, t: int) -> None:
        with self.lock:
            ep = self.drawer.ep
            if ep is None:
                return
            t = min(max(t, 0), len(ep.pose) - 1)
            with self.server.atomic():
                self.drawer.pose(t)
                self.drawer.rays(t, self.show_rays.value)
                for kind, h in self.drawer.trails.items():
                    h.visible = self.show_trails.value
                    if self.show_trails.value:
                        h.points = paths(ep, kind, t)
            self.info.content = self._info(ep, t)

    @staticmethod
    def _info(ep: Episode, t: int) -> str:
        lines = [f"**step {t} / {ep.steps}** · t = {ep.time[t]:.2f} s"]
        if t > 0:
            terms = ", ".join(f"{n} {v:+.3f}" for n, v in zip(ep.terms, ep.term_values[t - 1], strict=True))
            lines.append(f"reward {ep.reward[t - 1]:+.3f} ({terms})")
            lines.append(f"return so far {ep.reward[:t].sum():+.3f}")
        return "  \n".join(lines)

    def _set_playing(self, playing: bool) -> None:
        self.playing = playing
        self.play.label = "Pause" if playing else "Play"
        self.play.icon = viser.Icon.PLAYER_PAUSE if playing else viser.Icon.PLAYER_PLAY

    def toggle(self) -> None:
        with self.lock:
            ep = self.drawer.ep
            if ep is None:
                return
            if not self.playing and self.timestep.value >= ep.steps:
                self.timestep.value = 0  # play from the start again
            self._set_playing(not self.playing)

    def player(self, stop: threading.Event) -> None:
        """Advance the slider one decision at a time, at the recorded pace times the speed."""
        while not stop.is_set():
            ep = self.drawer.ep
            dt = decision_period(ep) if ep is not None else 0.1
            stop.wait(max(dt / self.speed.value, 1 / 60))
            with self.lock:
                if not self.playing or self.drawer.ep is None:
                    continue
                if self.timestep.value >= self.drawer.ep.steps:
                    self._set_playing(False)  # stop at the end
                else:
                    self.timestep.value = int(self.timestep.value) + 1


def serve(input_path: str | Path, host: str = "127.0.0.1", port: int = 8080) -> ViewerHandle:
    """Start the live viewer on host:port (viser takes the next free port if it is taken)."""
    runs = find_runs(input_path)
    label, path = next(iter(runs.items()))
    episodes = load_episodes(path)  # fail on a bad input before binding a port
    with _quiet():
        server = viser.ViserServer(host=host, port=port, label="boxpush2d", verbose=False)
    try:
        live = _Live(server, runs)
        live.load_run(label, episodes)
        handle = ViewerHandle(server, _url(host, server.get_port()), live.episode, live.timestep, live.play, live.run)
        threading.Thread(target=live.player, args=(handle._stop,), daemon=True, name="viewer-player").start()
    except BaseException:
        with _quiet():
            server.stop()
        raise
    return handle


# --- the offline export ---------------------------------------------------------------------------
def export_html(input_path: str | Path, out_file: str | Path) -> Path:
    """One self-contained HTML file that plays every episode in turn, offline, in a browser."""
    runs = find_runs(input_path)
    if len(runs) > 1:
        raise ViewerError(
            f"{input_path}: export takes one trajectory file or run directory; this holds "
            f"{len(runs)} runs ({', '.join(list(runs)[:5])}{', ...' if len(runs) > 5 else ''})"
        )
    episodes = load_episodes(next(iter(runs.values())))
    out = Path(out_file)
    # A throwaway server, loopback only, on any free port: the serializer records its messages.
    with _quiet():
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        drawer = SceneDrawer(server)
        drawer.draw(episodes[0])
        rec = server.get_scene_serializer()
        for i, ep in enumerate(episodes):
            if i:
                drawer.draw(ep)
            for h in drawer.trails.values():
                h.visible = True  # no GUI offline: show each episode's whole path
            dt = decision_period(ep)
            for t in range(len(ep.pose)):
                drawer.pose(t)
                drawer.rays(t)
                rec.insert_sleep(dt)
            rec.insert_sleep(1.0)  # a pause between episodes
        html = rec.as_html()
    finally:
        with _quiet():
            server.stop()
    from boxpush2d.files import write_text_atomic

    return write_text_atomic(out, html)


# --- the CLI entry point --------------------------------------------------------------------------
def view_main(input: Path, host: str, port: int, export: Path | None, block: bool = True) -> ViewerHandle | None:
    """`boxpush2d view`: export to HTML, or serve and print the URL (block until Ctrl-C)."""
    if export is not None:
        path = export_html(input, export)
        print(f"wrote {path}")
        return None
    handle = serve(input, host=host, port=port)
    print(handle.url, flush=True)
    if not block:
        return handle
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        handle.stop()
    return None
