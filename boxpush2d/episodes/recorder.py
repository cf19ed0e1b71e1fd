"""The one recorder: states and decisions of a boxpush2d env into an Episode.

`EpisodeRecorder` is driven by hand (the animator records several phase envs into one episode, each
phase's world clock starting at 0, so it passes the phase's time offset); `RecordEpisodes` is the
gymnasium wrapper that drives it for every episode of one env (training and evaluation).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from boxpush2d.episodes import labels
from boxpush2d.episodes.format import CONTACT_KINDS, Episode
from boxpush2d.scenes.spec import SceneSpec

ROWS = ("action", "reward", "terms", "began", "touching", "energy", "success", "collisions", "targets", "phase")


class EpisodeRecorder:
    """Accumulates states (`state`, T + 1 of them) and decisions (`step`, T) into one Episode.

    Reward terms are read from `info["reward/<name>"]`; `terms` fixes the order of those known in
    advance, others are added as they first appear and are 0 where a step lacks them. The rays are
    those of the env's agent sensor; when the layout changes between states (phases of different
    policies), the episode is stored without rays.
    """

    def __init__(self, bodies: list[str], terms: list[str] | tuple[str, ...] = (), rays: bool = True):
        self.bodies = list(bodies)
        self.terms = list(terms)
        self.record_rays = rays
        self.time: list[float] = []
        self.pose: list[list] = []
        self.velocity: list[list] = []
        self.rays: list[np.ndarray | None] = []
        self.tags: list[np.ndarray | None] = []
        self.rows: dict[str, list] = {k: [] for k in ROWS}
        self.layout: dict[str, Any] | None = None
        self._one_layout = True

    @property
    def steps(self) -> int:
        return len(self.rows["reward"])

    @property
    def total_reward(self) -> float:
        return float(np.sum(self.rows["reward"]))

    def state(self, env, t0: float = 0.0) -> None:
        """Record the world of `env` (a boxpush2d env, wrapped or not) at time t0 + its clock [s]."""
        env = env.unwrapped
        w = env.world
        self.time.append(t0 + w.time)
        self.pose.append([w.pose(n) for n in self.bodies])
        self.velocity.append([w.velocity(n) for n in self.bodies])
        sensor = env.sensors.get("agent") if self.record_rays else None
        if sensor is None:
            self._one_layout &= not any(r is not None for r in self.rays)
            self.rays.append(None)
            self.tags.append(None)
            return
        layout = sensor.layout.to_dict()
        if self.layout is None:
            self.layout = layout
            self._one_layout &= not self.rays
        elif layout != self.layout:
            self._one_layout = False
        names = layout["tags"]
        self.rays.append(np.array(sensor.last_fractions, dtype=np.float32))
        self.tags.append(np.array([names.index(t) if t in names else -1 for t in sensor.last_tags], dtype=np.int8))

    def step(
        self,
        action,
        reward: float,
        info: dict[str, Any],
        began: list[str] | None = None,
        collisions: int | None = None,
        success: bool | None = None,
        targets: int | None = None,
        phase: str | None = None,
    ) -> None:
        """Record one decision; `began`, `collisions`, `success` and `targets` default to the env's info
        (the animator gives its own: contacts going on across a phase switch did not begin, and its
        counts run over the whole animation). `phase` (one of `labels.PHASES`) is the controller's; by
        default it is `push` while the agent touches a box in the decision, else `navigate`."""
        r = self.rows
        terms = {k[len("reward/") :]: float(v) for k, v in info.items() if k.startswith("reward/")}
        self.terms += [t for t in terms if t not in self.terms]
        began = info["contacts_began"] if began is None else began
        r["action"].append(np.atleast_1d(np.asarray(action, dtype=float)))
        r["reward"].append(float(reward))
        r["terms"].append(terms)
        r["began"].append([began.count(k) for k in CONTACT_KINDS])
        r["touching"].append([float(k in info["touching"]) for k in CONTACT_KINDS])
        r["energy"].append(float(info["energy"]))
        r["success"].append(bool(info["is_success"]) if success is None else success)
        r["collisions"].append(int(info["collisions"]) if collisions is None else collisions)
        r["targets"].append(int(info["targets"]) if targets is None else targets)
        r["phase"].append(labels.phase_index(phase or labels.phase_from_contact(info["touching"])))

    def mark_success(self) -> None:
        """Mark the last decision as the one that finished the task."""
        if self.steps:
            self.rows["success"][-1] = True

    def episode(
        self,
        scene: SceneSpec,
        seed: int | None,
        meta: dict[str, Any],
        env_id: str = "",
        env_kwargs: dict[str, Any] | None = None,
    ) -> Episode:
        r, steps, n = self.rows, self.steps, len(self.bodies)
        width = max([len(a) for a in r["action"]] or [1])
        action = np.zeros((steps, width))
        for i, a in enumerate(r["action"]):  # phases of different action sizes pad with 0
            action[i, : len(a)] = a
        layout = self.layout if self._one_layout and self.layout is not None else None
        return Episode(
            scene=scene,
            bodies=list(self.bodies),
            terms=list(self.terms),
            time=np.array(self.time, dtype=float),
            pose=np.array(self.pose, dtype=float).reshape(steps + 1, n, 3),
            velocity=np.array(self.velocity, dtype=float).reshape(steps + 1, n, 3),
            action=action,
            reward=np.array(r["reward"], dtype=float),
            term_values=np.array([[row.get(t, 0.0) for t in self.terms] for row in r["terms"]]).reshape(
                steps, len(self.terms)
            ),
            began=np.array(r["began"], dtype=np.int16).reshape(-1, len(CONTACT_KINDS)),
            touching=np.array(r["touching"], dtype=np.int8).reshape(-1, len(CONTACT_KINDS)),
            energy=np.array(r["energy"], dtype=float),
            success=np.array(r["success"], dtype=bool),
            collisions=np.array(r["collisions"], dtype=np.int32),
            targets=np.array(r["targets"], dtype=np.int32),
            phase=np.array(r["phase"], dtype=np.int8),
            rays=np.stack(self.rays) if layout else None,
            ray_tags=np.stack(self.tags) if layout else None,
            ray_tag_names=list(layout["tags"]) if layout else [],
            ray_angles=list(layout["angles"]) if layout else [],
            ray_length=float(layout["length"]) if layout else 0.0,
            ray_offsets=list(layout["offsets"]) if layout else [],
            ray_owner=str(layout["owner"]) if layout else "",
            env_id=env_id,
            env_kwargs=env_kwargs or {},
            seed=seed,
            meta=meta,
        )


def start_recording(env, rays: bool = True) -> EpisodeRecorder:
    """A recorder for the episode a boxpush2d env (wrapped or not) has just been reset into."""
    u = env.unwrapped
    recorder = EpisodeRecorder(list(u.world.names), list(u.weights), rays=rays)
    recorder.state(u)
    return recorder


def finish_recording(
    recorder: EpisodeRecorder, env, seed: int | None, info: dict[str, Any], env_id: str, env_kwargs: dict | None
) -> Episode:
    """The finished episode of `env`, its last step's `info` giving the final measures."""
    u = env.unwrapped
    meta = {
        "goal_distance": info["goal_distance"],
        "orientation_error": info["orientation_error"],
        "box_outside": info.get("box_outside"),
        "agent": u.agent_name,
        "box": u.box_name,
        "return": recorder.total_reward,
    }
    return recorder.episode(u.scene, seed, meta, env_id, env_kwargs)


class RecordEpisodes(gym.Wrapper):
    """Records every finished episode of a boxpush2d env into `self.episodes` (Episode objects)."""

    def __init__(self, env: gym.Env, rays: bool = True, env_id: str = "", env_kwargs: dict | None = None):
        super().__init__(env)
        self.record_rays = rays
        self.env_id = env_id or (env.spec.id if env.spec is not None else "")
        self.env_kwargs = env_kwargs or {}
        self.episodes: list[Episode] = []
        self._recorder: EpisodeRecorder | None = None
        self._seed: int | None = None

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        self._seed = seed
        self._recorder = start_recording(self.env, self.record_rays)
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._recorder.step(action, reward, info)
        self._recorder.state(self.env)
        if terminated or truncated:
            self.episodes.append(self._finish(info))
        return obs, reward, terminated, truncated, info

    def _finish(self, info) -> Episode:
        return finish_recording(self._recorder, self.env, self._seed, info, self.env_id, self.env_kwargs)
