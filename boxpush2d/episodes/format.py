"""The trajectory file: what happened in one or many episodes, saved without pickle.

Format `boxpush2d-trajectory`, version 3: one `.npz` archive (numpy, `allow_pickle=False`) holding
a JSON header as a uint8 array under `header`, and per episode i the arrays `e{i}/<name>`:

    time      (T+1,)        [s] simulated time; row 0 is the state after reset
    pose      (T+1, B, 3)   x [m], y [m], angle [rad] of every body named in header `bodies`
    velocity  (T+1, B, 3)   vx, vy [m/s], omega [rad/s]
    action    (T, A)        the action as the policy gave it (float64)
    reward    (T,)          the env's reward
    terms     (T, K)        every weighted reward term, named in header `terms`
    began     (T, C)        contacts that began in the decision, per kind in header `contact_kinds`
    touching  (T, C)        1 where that kind of pair touched during the decision
    energy    (T,)          [J] work against floor friction on the boxes in the decision
    success   (T,)          1 on the decision that finished the goal
    collisions, targets (T,) the episode's running counts of agent collisions and targets
    phase     (T,)          index into header `phases` (navigate, push, settle, rest) of the decision
    contact_box    (T+1,)   index into `bodies` of the box the agent touches, -1 when none
    contact_face   (T+1,)   index into header `faces` (+x, +y, -x, -y: outward normal in the box's frame)
    contact_offset (T+1,)   [m] where along that face, from its middle (see `episodes.labels`)
    rays      (T+1, R)      optional: hit fraction of each agent ray
    ray_tags  (T+1, R)      optional: index into header `ray_tags` of the tag hit, -1 on a miss

Each header episode carries the scene (a SceneSpec as data), the env id and kwargs, the seed, the
ray layout of the recorded sensor (`ray_owner`, per ray `ray_angles` [rad] from the owner's heading and
`ray_offsets` [m] from its centre to where the ray starts, `ray_length` [m]; see
`RayLayout.to_dict()`, `Episode.ray_layout`), and free-form `meta`.

The agent's facing is its recorded angle, its direction of travel comes from its velocity
(`Episode.travel`), so the two stay apart.

Older files still load. Version 1 (no `ray_offsets`, no `ray_owner`): its rays were the agent's and
started at its radius, so that is what the migration fills in. Versions 1 and 2 (no phases, no contact):
the phase is `push` where the agent touched a box in the decision and `navigate` elsewhere, the contact
comes from the poses, as a plain env episode records them.
"""

from __future__ import annotations

import json
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from boxpush2d.episodes import labels
from boxpush2d.errors import BoxPushError
from boxpush2d.files import RunDir, atomic_path
from boxpush2d.physics.raylayout import RayLayout
from boxpush2d.scenes.spec import SceneSpec

FORMAT = "boxpush2d-trajectory"
VERSION = 3
READS = (1, 2, 3)  # versions load_trajectory accepts; older ones are migrated on load
TRAJECTORY_FILE = RunDir.TRAJECTORIES  # the name of a run's (or an animation's) trajectories
CONTACT_KINDS = (
    "agent-box", "agent-obstacle", "agent-wall", "agent-agent", "box-box", "box-obstacle", "box-wall",
)  # fmt: skip
ARRAYS = ("time", "pose", "velocity", "action", "reward", "terms", "began", "touching", "energy", "success",
          "collisions", "targets")  # fmt: skip
LABELS = ("phase", "contact_box", "contact_face", "contact_offset")  # since version 3


class TrajectoryError(BoxPushError):
    """A trajectory file that is missing, truncated, corrupt or of another version."""


@dataclass
class Episode:
    scene: SceneSpec
    bodies: list[str]
    terms: list[str]
    time: np.ndarray
    pose: np.ndarray
    velocity: np.ndarray
    action: np.ndarray
    reward: np.ndarray
    term_values: np.ndarray
    began: np.ndarray
    touching: np.ndarray
    energy: np.ndarray
    success: np.ndarray
    collisions: np.ndarray
    targets: np.ndarray
    rays: np.ndarray | None = None
    ray_tags: np.ndarray | None = None
    ray_tag_names: list[str] = field(default_factory=list)
    ray_angles: list[float] = field(default_factory=list)
    ray_length: float = 0.0
    ray_offsets: list[float] = field(default_factory=list)
    ray_owner: str = ""
    env_id: str = ""
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    seed: int | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    phase: np.ndarray | None = None  # (T,) index into labels.PHASES; None: from contact (see __post_init__)
    contact_box: np.ndarray | None = None  # (T+1,) index into bodies, -1: none
    contact_face: np.ndarray | None = None  # (T+1,) index into labels.FACES, -1: none
    contact_offset: np.ndarray | None = None  # (T+1,) [m]

    def __post_init__(self) -> None:
        # Labels not given (older files, hand-made episodes) are what a plain env episode records.
        if self.phase is None:
            k = CONTACT_KINDS.index("agent-box")
            touched = np.asarray(self.touching).reshape(-1, len(CONTACT_KINDS))[:, k] > 0
            self.phase = np.where(touched, labels.phase_index("push"), labels.phase_index("navigate")).astype(np.int8)
        if self.contact_box is None or self.contact_face is None or self.contact_offset is None:
            self.contact_box, self.contact_face, self.contact_offset = labels.box_contacts(
                self.scene, self.bodies, self.pose, self.agent
            )

    @property
    def agent(self) -> str:
        """The agent the episode is about: the one named in meta, else the scene's first."""
        name = self.meta.get("agent") or self.ray_owner
        return name if name in self.bodies else (self.scene.agents[0].name if self.scene.agents else "")

    def phases(self) -> list[str]:
        """The phase name of every decision."""
        return [labels.PHASES[int(k)] for k in self.phase]

    def travel(self, name: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(T+1,) speed [m/s] and direction of travel [rad] of a body (NaN while it stands still)."""
        return labels.travel(self.velocity[:, self.body_index(name or self.agent)])

    @property
    def steps(self) -> int:
        return len(self.reward)

    @property
    def succeeded(self) -> bool:
        return bool(self.success.any())

    def body_index(self, name: str) -> int:
        return self.bodies.index(name)

    def path(self, name: str) -> np.ndarray:
        """(T+1, 3) poses of one body."""
        return self.pose[:, self.body_index(name), :]

    def term(self, name: str) -> np.ndarray:
        return self.term_values[:, self.terms.index(name)]

    @property
    def has_rays(self) -> bool:
        return self.rays is not None and self.ray_tags is not None and len(self.ray_angles) > 0

    @property
    def ray_layout(self) -> RayLayout:
        """The recorded rays' layout from the header (drawn, not cast: a header holds no filter)."""
        owner = self.ray_owner if self.ray_owner in self.bodies else self.agent
        return RayLayout(owner=owner, angles=self.ray_angles, offsets=self.ray_offsets, length=self.ray_length,
                         tags=tuple(self.ray_tag_names))  # fmt: skip

    def ray_segments(self, t: int) -> tuple[np.ndarray, np.ndarray, list[str | None]]:
        """The recorded rays at state t in the world frame: starts (R, 2), ends (R, 2) and the tag hit."""
        layout = self.ray_layout
        start, end = layout.ray_segments(self.path(layout.owner)[t], np.asarray(self.rays[t], dtype=float))
        names = self.ray_tag_names
        tags = [names[k] if 0 <= k < len(names) else None for k in self.ray_tags[t]]
        return start, end, tags

    def header(self) -> dict[str, Any]:
        return {
            "scene": self.scene.to_dict(),
            "bodies": self.bodies,
            "terms": self.terms,
            "contact_kinds": list(CONTACT_KINDS),
            "ray_tags": self.ray_tag_names,
            "ray_angles": self.ray_angles,
            "ray_length": self.ray_length,
            "ray_offsets": self.ray_offsets,
            "ray_owner": self.ray_owner,
            "phases": list(labels.PHASES),
            "faces": list(labels.FACES),
            "env_id": self.env_id,
            "env_kwargs": self.env_kwargs,
            "seed": self.seed,
            "steps": self.steps,
            "meta": self.meta,
        }


def _arrays(ep: Episode) -> dict[str, np.ndarray]:
    out = {
        "time": ep.time, "pose": ep.pose, "velocity": ep.velocity, "action": ep.action, "reward": ep.reward,
        "terms": ep.term_values, "began": ep.began, "touching": ep.touching, "energy": ep.energy,
        "success": ep.success, "collisions": ep.collisions, "targets": ep.targets,
        "phase": ep.phase, "contact_box": ep.contact_box, "contact_face": ep.contact_face,
        "contact_offset": ep.contact_offset,
    }  # fmt: skip
    if ep.rays is not None:
        out["rays"], out["ray_tags"] = ep.rays, ep.ray_tags
    return out


def save_trajectory(path: str | os.PathLike, episodes: list[Episode], meta: dict[str, Any] | None = None) -> Path:
    """Write atomically: a reader never sees half a file."""
    path = Path(path)
    header = {
        "format": FORMAT,
        "version": VERSION,
        "meta": meta or {},
        "episodes": [e.header() for e in episodes],
    }
    arrays = {"header": np.frombuffer(json.dumps(header, default=_json_default).encode(), dtype=np.uint8)}
    for i, ep in enumerate(episodes):
        for name, arr in _arrays(ep).items():
            arrays[f"e{i}/{name}"] = np.asarray(arr)
    with atomic_path(path) as tmp:
        np.savez_compressed(tmp, **arrays)
    return path


def _json_default(v):
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, SceneSpec):
        return v.to_dict()
    raise TypeError(f"cannot store {type(v).__name__} in a trajectory header")


def trajectory_path(path: str | os.PathLike) -> Path:
    """A trajectory file itself, or the final evaluation's trajectories of a run directory."""
    path = Path(path)
    if path.is_dir():
        found = path / TRAJECTORY_FILE
        if not found.exists():
            raise TrajectoryError(f"{path}: a folder without {TRAJECTORY_FILE} (is it a finished run?)")
        return found
    return path


def _migrate_v1(h: dict[str, Any], scene: SceneSpec) -> dict[str, Any]:
    """Version 1 recorded only the agent's rays, starting at its radius."""
    if h.get("ray_angles"):
        agent = scene.agent(h.get("meta", {}).get("agent") or None)
        h = {**h, "ray_owner": agent.name, "ray_offsets": [float(agent.radius)] * len(h["ray_angles"])}
    return h


MAX_FILE_BYTES = 2 * 2**30  # uncompressed, all arrays together


def load_trajectory(path: str | os.PathLike) -> tuple[list[Episode], dict[str, Any]]:
    """Episodes and the file's meta from a trajectory file or a run directory (its TRAJECTORY_FILE);
    a clear TrajectoryError for anything that is not a valid file."""
    path = trajectory_path(path)
    if not path.is_file():
        raise TrajectoryError(f"{path}: {'is a directory' if path.is_dir() else 'file not found'}")
    try:
        with zipfile.ZipFile(path) as z:
            if sum(i.file_size for i in z.infolist()) > MAX_FILE_BYTES:
                raise TrajectoryError(f"{path}: over {MAX_FILE_BYTES // 2**30} GiB uncompressed; not a trajectory file")
        with np.load(path, allow_pickle=False) as data:
            files = dict(data.items())
    except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError) as err:
        raise TrajectoryError(f"{path}: not a readable trajectory file (truncated or corrupt: {err})") from None
    if "header" not in files:
        raise TrajectoryError(f"{path}: no header; not a {FORMAT} file")
    try:
        header = json.loads(files["header"].tobytes().decode())
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as err:
        raise TrajectoryError(f"{path}: corrupt header ({err})") from None
    if not isinstance(header, dict):
        raise TrajectoryError(f"{path}: the header is a JSON {type(header).__name__}, not an object")
    if header.get("format") != FORMAT:
        raise TrajectoryError(f"{path}: format '{header.get('format')}', expected '{FORMAT}'")
    version = header.get("version")
    if version not in READS or isinstance(version, bool):
        raise TrajectoryError(
            f"{path}: trajectory version {version}; this boxpush2d reads versions {', '.join(map(str, READS))}"
        )
    headers = header.get("episodes", [])
    if not isinstance(headers, list) or not all(isinstance(h, dict) for h in headers):
        raise TrajectoryError(f"{path}: header 'episodes' must be a list of objects")
    if not isinstance(header.get("meta", {}), dict):
        raise TrajectoryError(f"{path}: header 'meta' must be an object")
    episodes = [_episode(path, i, h, files, version) for i, h in enumerate(headers)]
    return episodes, header.get("meta", {})


def _strings(v: Any) -> bool:
    return isinstance(v, list) and all(isinstance(x, str) for x in v)


def _numbers(v: Any) -> bool:
    return isinstance(v, list) and all(isinstance(x, int | float) and not isinstance(x, bool) for x in v)


def _episode(path: Path, i: int, h: dict[str, Any], files: dict[str, np.ndarray], version: int) -> Episode:
    """One episode's header and arrays, checked for type, shape, range and names."""

    def fail(problem: str):
        raise TrajectoryError(f"{path}: episode {i}: {problem}")

    for key, ok, want in (
        ("bodies", _strings, "a list of body names"),
        ("terms", _strings, "a list of reward term names"),
        ("ray_tags", _strings, "a list of tag names"),
        ("ray_angles", _numbers, "a list of angles"),
    ):
        if key not in h:
            if key in ("bodies", "terms"):
                fail(f"the header lacks '{key}'")
        elif not ok(h[key]):
            fail(f"header '{key}' must be {want}")
    for key in ("env_kwargs", "meta"):
        if not isinstance(h.get(key, {}), dict):
            fail(f"header '{key}' must be an object")
    if not isinstance(h.get("ray_length", 0.0), int | float) or isinstance(h.get("ray_length"), bool):
        fail("header 'ray_length' must be a number")
    if not isinstance(h.get("env_id", ""), str):
        fail("header 'env_id' must be a string")
    if not isinstance(h.get("seed"), int | None) or isinstance(h.get("seed"), bool):
        fail("header 'seed' must be an integer or null")
    try:
        scene = SceneSpec.model_validate(h.get("scene"))
    except Exception as err:  # noqa: BLE001 - any schema problem means a corrupt header
        fail(f"invalid scene ({str(err).splitlines()[0]})")
    if version == 1:
        try:
            h = _migrate_v1(h, scene)
        except Exception as err:  # noqa: BLE001 - a v1 header naming an agent its scene lacks
            fail(f"cannot migrate its version 1 rays ({err})")
    if not _numbers(h.get("ray_offsets", [])) or not isinstance(h.get("ray_owner", ""), str):
        fail("header 'ray_offsets' must be a list of numbers and 'ray_owner' a body name")
    known = {a.name for a in scene.agents} | {b.name for b in scene.boxes}
    unknown = [b for b in h["bodies"] if b not in known]
    if unknown:
        fail(f"bodies {', '.join(unknown)} are not agents or boxes of its scene")
    if h.get("ray_owner") and h["ray_owner"] not in h["bodies"]:
        fail(f"header 'ray_owner' {h['ray_owner']!r} is not one of its bodies")
    missing = [n for n in ARRAYS if f"e{i}/{n}" not in files]
    if missing:
        fail(f"lacks arrays {', '.join(missing)}")
    a = {n: files[f"e{i}/{n}"] for n in ARRAYS}
    for n in ("rays", "ray_tags"):
        if f"e{i}/{n}" in files:
            a[n] = files[f"e{i}/{n}"]
    not_numeric = [n for n, v in a.items() if v.dtype.kind not in "biuf"]
    if not_numeric:
        fail(f"arrays {', '.join(not_numeric)} are not numeric")
    if a["reward"].ndim != 1:
        fail(f"'reward' must be 1-d, got shape {a['reward'].shape}")
    t, nb, nc = len(a["reward"]), len(h["bodies"]), len(CONTACT_KINDS)
    shapes = {
        "time": (t + 1,), "pose": (t + 1, nb, 3), "velocity": (t + 1, nb, 3), "terms": (t, len(h["terms"])),
        "began": (t, nc), "touching": (t, nc), "energy": (t,), "success": (t,), "collisions": (t,), "targets": (t,),
    }  # fmt: skip
    if "rays" in a or "ray_tags" in a:
        n_rays = len(h.get("ray_angles", []))
        shapes.update(rays=(t + 1, n_rays), ray_tags=(t + 1, n_rays))
    bad = [
        f"{n} {a[n].shape} (expected {want})" for n, want in shapes.items() if a.get(n, np.empty(want)).shape != want
    ]
    if a["action"].ndim != 2 or len(a["action"]) != t:
        bad.append(f"action {a['action'].shape} (expected ({t}, A))")
    if bad:
        fail(f"arrays of inconsistent shape: {'; '.join(bad)}")
    if ("rays" in a) != ("ray_tags" in a):
        fail("'rays' and 'ray_tags' come together")
    if "rays" in a and len(h.get("ray_offsets", [])) != len(h.get("ray_angles", [])):
        fail(f"{len(h.get('ray_angles', []))} ray angles but {len(h.get('ray_offsets', []))} ray offsets")
    size = max(scene.arena.width, scene.arena.height)
    if any(not 0.0 <= float(o) <= size for o in h.get("ray_offsets", [])):
        fail(f"ray offsets must lie in [0, {size}] m (the arena's size)")
    if not 0.0 <= float(h.get("ray_length", 0.0)) <= 10 * size:
        fail(f"ray_length must lie in [0, {10 * size}] m")
    if any(not abs(float(x)) <= 100.0 for x in h.get("ray_angles", [])):
        fail("ray angles must be finite angles [rad]")
    nonfinite = [n for n, v in a.items() if v.dtype.kind == "f" and not np.isfinite(v).all()]
    if nonfinite:
        fail(f"non-finite values in {', '.join(nonfinite)}")
    reach = 10 * max(scene.arena.width, scene.arena.height)  # far outside the arena: not a recording
    if np.abs(a["pose"][..., :2]).max(initial=0.0) > reach or np.abs(a["pose"][..., 2]).max(initial=0.0) > 1e6:
        fail(f"poses lie far outside the {scene.arena.width} x {scene.arena.height} m arena")
    if "rays" in a:
        if a["rays"].size and (a["rays"].min() < 0 or a["rays"].max() > 1):
            fail("ray hit fractions must lie in [0, 1]")
        if a["ray_tags"].dtype.kind not in "iu" or (
            a["ray_tags"].size and not (a["ray_tags"].min() >= -1 and a["ray_tags"].max() < len(h.get("ray_tags", [])))
        ):
            fail(
                f"ray_tags must be integers in -1..{len(h.get('ray_tags', [])) - 1} (indices into the header's ray_tags)"
            )
    found = {n: files[f"e{i}/{n}"] for n in LABELS if f"e{i}/{n}" in files}
    if version >= 3:
        missing = [n for n in LABELS if n not in found]
        if missing:
            fail(f"lacks arrays {', '.join(missing)}")
        bad = [n for n in LABELS[1:] if found[n].shape != (t + 1,)] + (
            ["phase"] if found["phase"].shape != (t,) else []
        )
        bad += [n for n, v in found.items() if v.dtype.kind not in "biuf" or not np.isfinite(v).all()]
        if bad or not np.isin(found["phase"], range(len(labels.PHASES))).all():
            fail(f"invalid label arrays: {', '.join(sorted(set(bad))) or 'phase'}")
        if not np.isin(found["contact_face"], range(-1, len(labels.FACES))).all():
            fail(f"contact_face must be -1 or an index into {', '.join(labels.FACES)}")
    meta = h.get("meta", {})
    for role in ("agent", "box"):
        if meta.get(role) is not None and meta[role] not in h["bodies"]:
            fail(f"meta.{role} '{meta[role]}' is not one of its bodies ({', '.join(h['bodies'])})")
    return Episode(
        scene=scene,
        bodies=list(h["bodies"]),
        terms=list(h["terms"]),
        time=a["time"],
        pose=a["pose"].astype(float),
        velocity=a["velocity"],
        action=a["action"],
        reward=a["reward"],
        term_values=a["terms"],
        began=a["began"],
        touching=a["touching"],
        energy=a["energy"],
        success=a["success"],
        collisions=a["collisions"],
        targets=a["targets"],
        rays=a.get("rays"),
        ray_tags=a.get("ray_tags"),
        ray_tag_names=list(h.get("ray_tags", [])),
        ray_angles=list(h.get("ray_angles", [])),
        ray_length=float(h.get("ray_length", 0.0)),
        ray_offsets=[float(o) for o in h.get("ray_offsets", [])],
        ray_owner=str(h.get("ray_owner", "")),
        env_id=h.get("env_id", ""),
        env_kwargs=h.get("env_kwargs", {}),
        seed=h.get("seed"),
        meta=meta,
        **found,  # absent before version 3: __post_init__ derives them
    )  # fmt: skip
