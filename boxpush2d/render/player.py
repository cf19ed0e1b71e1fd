"""A small static player page: every episode drawn top-down on a canvas, with playback controls.

viser's export plays all episodes as one timeline and leaves its GUI out; this page is one
self-contained HTML file (no library, nothing fetched) with an episode choice, play/pause, speed and
a scrub slider over the recorded states. `boxpush2d view INPUT --player FILE` writes it.
Poses between states are interpolated linearly, as the glTF export's keyframes are.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from boxpush2d.episodes import Episode, load_trajectory
from boxpush2d.errors import BoxPushError
from boxpush2d.render.meshes import agent_marker, arena_walls
from boxpush2d.scenes.geometry import obstacle_polygon, rect_polygon
from boxpush2d.scenes.io import write_text_atomic

SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0)


def _poly(p) -> list[list[float]]:
    return np.round(np.asarray(p, dtype=float), 6).tolist()


def episode_data(i: int, ep: Episode) -> dict[str, Any]:
    """What the page draws of one episode, as plain JSON data."""
    s = ep.scene
    agents, boxes = {a.name: a for a in s.agents}, {b.name: b for b in s.boxes}
    bodies = []
    for name in ep.bodies:
        if name in agents:
            a = agents[name]
            bodies.append({"name": name, "kind": "agent", "radius": a.radius, "color": list(a.color),
                           "marker": _poly(agent_marker(a.radius))})  # fmt: skip
        elif name in boxes:
            b = boxes[name]
            bodies.append(
                {"name": name, "kind": "box", "outline": _poly(rect_polygon((0, 0), b.size)), "color": list(b.color)}
            )
    goals = [_poly(rect_polygon(g.position, s.box(g.box).size, g.angle or 0.0)) for g in s.box_goals()]
    return {
        "label": f"{i}: seed {ep.seed} · {'success' if ep.succeeded else 'fail'} · {ep.steps} steps",
        "arena": [s.arena.width, s.arena.height, s.arena.wall_thickness],
        "walls": [_poly(p) for _, p in arena_walls(s)],
        "obstacles": [
            {"name": o.name, "outline": _poly(obstacle_polygon(o)), "color": list(o.color)} for o in s.obstacles
        ],
        "goals": goals,
        "bodies": bodies,
        "time": (np.asarray(ep.time) - ep.time[0]).tolist(),
        "pose": ep.pose.tolist(),  # (T+1, B, 3): x, y, theta per body
    }


def export_player(input_path: str | Path, out_file: str | Path) -> Path:
    eps, _ = load_trajectory(input_path)
    if not eps:
        raise BoxPushError(f"{input_path}: the trajectory file holds no episodes")
    data = json.dumps({"episodes": [episode_data(i, ep) for i, ep in enumerate(eps)], "speeds": SPEEDS})
    html = PAGE.replace("__DATA__", data.replace("</", "<\\/"))  # nothing in the data can close the script
    return write_text_atomic(Path(out_file), html)


PAGE = """<!doctype html>
<html><head><meta charset="utf-8"><title>boxpush2d episodes</title>
<style>
 body { font: 14px system-ui, sans-serif; margin: 12px; background: #f4f3ef; }
 #bar { display: flex; gap: 10px; align-items: center; margin-bottom: 8px; flex-wrap: wrap; }
 #scrub { width: 360px; } canvas { background: #e1ded6; border: 1px solid #999; }
</style></head><body>
<div id="bar">
 <label>episode <select id="episode" aria-label="episode"></select></label>
 <button id="play" aria-label="play">Play</button>
 <label>speed <select id="speed" aria-label="speed"></select></label>
 <input id="scrub" type="range" min="0" value="0" step="1" aria-label="scrub">
 <span id="clock">t 0.00 s</span>
</div>
<canvas id="view" width="800" height="600"></canvas>
<script>
const DATA = __DATA__;
const $ = (id) => document.getElementById(id);
const canvas = $("view"), ctx = canvas.getContext("2d");
const state = {episode: 0, t: 0.0, playing: false, speed: 1.0, last: null};
DATA.episodes.forEach((e, i) => $("episode").add(new Option(e.label, i)));
DATA.speeds.forEach((s) => $("speed").add(new Option(s + "x", s, s === 1, s === 1)));

function ep() { return DATA.episodes[state.episode]; }
function duration() { const t = ep().time; return t[t.length - 1]; }
function index(t) {  // the state at or before time t
  const times = ep().time; let k = 0;
  while (k + 1 < times.length && times[k + 1] <= t + 1e-9) k++;
  return k;
}
function pose(b, t) {  // linear between recorded states, as the glTF keyframes
  const e = ep(), times = e.time, k = index(t), a = e.pose[k][b];
  if (k + 1 >= times.length) return a.slice();
  const c = e.pose[k + 1][b], u = (t - times[k]) / (times[k + 1] - times[k]);
  return [0, 1, 2].map((j) => a[j] + u * (c[j] - a[j]));
}
function view() {
  const [w, h, th] = ep().arena, pad = th + 0.2;
  const scale = Math.min(canvas.width / (w + 2 * pad), canvas.height / (h + 2 * pad));
  return (x, y) => [(x + pad) * scale, canvas.height - (y + pad) * scale];
}
function fill(pts, color, px, stroke) {
  ctx.beginPath(); pts.forEach(([x, y], i) => { const [u, v] = px(x, y); i ? ctx.lineTo(u, v) : ctx.moveTo(u, v); });
  ctx.closePath();
  if (color) { ctx.fillStyle = color; ctx.fill(); }
  if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 2; ctx.stroke(); }
}
function rgb(c) { return `rgb(${c[0]},${c[1]},${c[2]})`; }
function place(outline, p) {
  const c = Math.cos(p[2]), s = Math.sin(p[2]);
  return outline.map(([x, y]) => [p[0] + c * x - s * y, p[1] + s * x + c * y]);
}
function draw() {
  const e = ep(), px = view();
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  fill([[0, 0], [e.arena[0], 0], [e.arena[0], e.arena[1]], [0, e.arena[1]]], "#f7f5ef", px);
  e.walls.forEach((w) => fill(w, "#3c3c46", px));
  e.obstacles.forEach((o) => fill(o.outline, rgb(o.color), px));
  e.goals.forEach((g) => fill(g, null, px, "#28aa46"));
  e.bodies.forEach((b, i) => {
    const p = pose(i, state.t);
    if (b.kind === "box") { fill(place(b.outline, p), rgb(b.color), px, "#503214"); return; }
    const n = 32, circle = [...Array(n).keys()].map((k) => [b.radius * Math.cos(2 * Math.PI * k / n), b.radius * Math.sin(2 * Math.PI * k / n)]);
    fill(place(circle, p), rgb(b.color), px);
    fill(place(b.marker, p), "#fafafa", px);
  });
  $("clock").textContent = `t ${state.t.toFixed(2)} s / ${duration().toFixed(2)} s`;
  $("scrub").value = index(state.t);
}
function setEpisode(i) {
  state.episode = i; state.t = 0.0;
  $("scrub").max = ep().time.length - 1; $("episode").value = i; draw();
}
function setPlaying(on) {
  state.playing = on; state.last = null; $("play").textContent = on ? "Pause" : "Play";
  $("play").setAttribute("aria-label", on ? "pause" : "play");
}
function tick(now) {
  if (state.playing) {
    if (state.last !== null) state.t = Math.min(duration(), state.t + state.speed * (now - state.last) / 1000);
    state.last = now;
    if (state.t >= duration()) setPlaying(false);
    draw();
  }
  requestAnimationFrame(tick);
}
$("episode").addEventListener("change", (ev) => { setPlaying(false); setEpisode(Number(ev.target.value)); });
$("play").addEventListener("click", () => { if (state.t >= duration()) state.t = 0; setPlaying(!state.playing); });
$("speed").addEventListener("change", (ev) => { state.speed = Number(ev.target.value); });
$("scrub").addEventListener("input", (ev) => { setPlaying(false); state.t = ep().time[Number(ev.target.value)]; draw(); });
// For tests and the curious: where the page draws each body now.
window.player = {state, pose: (name) => pose(ep().bodies.findIndex((b) => b.name === name), state.t)};
setEpisode(0); requestAnimationFrame(tick);
</script></body></html>
"""
