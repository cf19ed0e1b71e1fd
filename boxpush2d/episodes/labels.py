"""Labels a character rig needs per step: the phase, the agent's facing apart from its travel, and its
contact with a box (which face, where along it).

Phases: `navigate` (walking to a box), `push` (pushing it), `settle` (fine alignment at the goal), `rest`
(done, stepping back or standing). The animator's controller knows its phase and records it; a plain env
episode records `push` while the agent touches a box in the decision and `navigate` otherwise.

Contact is geometric, from the recorded poses: the agent's disc within CONTACT_GAP of a box's rectangle.
The face is named by its outward normal in the box's frame (`+x` is the face the box's heading points
out of, `-x` the one behind it, `+y` its left side, `-y` its right); `offset` [m] is where along that face
the contact lies, measured from the face's middle along the box's y axis (±x faces) or x axis (±y faces).
"""

from __future__ import annotations

import numpy as np

from boxpush2d.scenes.spec import SceneSpec

PHASES = ("navigate", "push", "settle", "rest")
FACES = ("+x", "+y", "-x", "-y")
CONTACT_GAP = 0.05  # [m] pymunk lets bodies overlap a little and part by a little; closer than this touches
MOVING = 0.01  # [m/s] below this speed the agent has no direction of travel


def phase_index(name: str) -> int:
    if name not in PHASES:
        raise ValueError(f"unknown phase '{name}'; known: {', '.join(PHASES)}")
    return PHASES.index(name)


def phase_from_contact(touching: list[str] | tuple[str, ...]) -> str:
    """The phase of a decision of a plain env episode: push while the agent touches a box."""
    return "push" if "agent-box" in touching else "navigate"


def box_contacts(
    scene: SceneSpec, bodies: list[str], pose: np.ndarray, agent: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per state of `pose` (N, B, 3): the index into `bodies` of the box the agent touches (-1: none), the
    face (index into FACES, -1: none) and the offset along it [m] (0 without contact). With several boxes
    in reach, the nearest counts."""
    pose = np.asarray(pose, dtype=float)
    n = len(pose)
    box_i = np.full(n, -1, dtype=np.int16)
    face_i = np.full(n, -1, dtype=np.int8)
    offset = np.zeros(n)
    if agent not in bodies:
        return box_i, face_i, offset
    radius = scene.agent(agent).radius
    a = pose[:, bodies.index(agent), :2]
    best = np.full(n, np.inf)
    for box in scene.boxes:
        if box.name not in bodies:
            continue
        b = pose[:, bodies.index(box.name)]
        c, s = np.cos(b[:, 2]), np.sin(b[:, 2])
        dx, dy = a[:, 0] - b[:, 0], a[:, 1] - b[:, 1]
        u, v = c * dx + s * dy, -s * dx + c * dy  # the agent's centre in the box's frame
        hx, hy = 0.5 * box.size[0], 0.5 * box.size[1]
        cu, cv = np.clip(u, -hx, hx), np.clip(v, -hy, hy)
        outside = np.hypot(u - cu, v - cv)
        inside = np.minimum(hx - np.abs(u), hy - np.abs(v))  # centre inside the box: how deep
        gap = np.where(outside > 0, outside, -inside) - radius
        x_face = (np.abs(u) - hx) >= (np.abs(v) - hy)  # which face the centre lies beyond (most)
        face = np.where(x_face, np.where(u >= 0, 0, 2), np.where(v >= 0, 1, 3))
        along = np.where(x_face, cv, cu)
        take = (gap <= CONTACT_GAP) & (gap < best)
        best = np.where(take, gap, best)
        box_i[take] = bodies.index(box.name)
        face_i[take] = face[take]
        offset[take] = along[take]
    return box_i, face_i, offset


def travel(velocity: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Speed [m/s] and direction of travel [rad] (NaN while slower than MOVING) from velocities (N, 3)."""
    v = np.asarray(velocity, dtype=float)
    speed = np.hypot(v[:, 0], v[:, 1])
    direction = np.where(speed >= MOVING, np.arctan2(v[:, 1], v[:, 0]), np.nan)
    return speed, direction
