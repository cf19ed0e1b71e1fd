"""`Curriculum`: every scheduled env parameter, read from one file.

A file is an ML-Agents `environment_parameters` mapping, either bare or under the key
`environment_parameters:` (other sections of an mlagents-learn file, such as `behaviors:`, are
accepted and ignored), plus optionally our `schedules:` list:

    environment_parameters:
      scene_params.n_obstacles:
        curriculum:
          - name: easy
            completion_criteria: {measure: reward, behavior: Explore, threshold: 1.0,
                                  min_lesson_length: 100, signal_smoothing: true}
            value: 8
          - name: hard
            value: 10
      rewards.collision: {sampler_type: uniform, sampler_parameters: {min_value: -0.2, max_value: 0}}
    schedules:
      - {schedule: exponential, parameter: reward_params.penalty_offset, min: 0.5, max: 2.5, tau: 1e5}

Parameter names are the dotted keys of `BoxPushEnv.set_parameters`, which validates them.
"""

from __future__ import annotations

import os
from collections import deque
from typing import Any

import numpy as np

from boxpush2d.config import parse_model, unknown_name_message
from boxpush2d.curriculum.lessons import (
    EpisodeEnd,
    Lesson,
    LessonChange,
    LessonTrack,
    ParameterCurriculum,
)
from boxpush2d.curriculum.samplers import Sampler
from boxpush2d.curriculum.schedules import SCHEDULES, TRACKS, Schedule
from boxpush2d.errors import ConfigError

SECTIONS = ("environment_parameters", "schedules")
# The other sections of an mlagents-learn config: accepted so that such a file loads unchanged.
MLAGENTS_SECTIONS = (
    "behaviors",
    "checkpoint_settings",
    "debug",
    "default_settings",
    "engine_settings",
    "env_settings",
    "torch_settings",
)
STATE_VERSION = 1


class Curriculum:
    """Current values of every scheduled parameter, advanced by `update` once per episode."""

    def __init__(
        self,
        parameters: dict[str, ParameterCurriculum] | None = None,
        schedules: tuple[Schedule, ...] | list[Schedule] = (),
    ):
        parameters = parameters or {}
        self.tracks: dict[str, Any] = {p: LessonTrack(p, c) for p, c in parameters.items()}
        for s in schedules:
            if s.parameter in self.tracks:
                raise ConfigError([f"{s.parameter}: scheduled twice"])
            self.tracks[s.parameter] = TRACKS[type(s)](s)
        # ML-Agents' reward buffer: one for all parameters, as long as the longest min_lesson_length.
        cap = max([1, *(c.max_lesson_length for c in parameters.values())])
        self._returns: deque[float] = deque(maxlen=cap)
        self._successes: deque[bool] = deque(maxlen=cap)
        self.timesteps = 0
        self.last_changes: list[LessonChange] = []  # what the latest `update` changed

    @classmethod
    def from_dict(cls, raw: Any, source: str | None = None) -> Curriculum:
        return cls(*_parse(raw, source))

    @property
    def parameters(self) -> tuple[str, ...]:
        return tuple(self.tracks)

    def update(self, episode_return: float, success: bool, timesteps: int, total_timesteps: int) -> bool:
        """Record a finished episode; True when any lesson changed (see `last_changes`)."""
        self.timesteps = int(timesteps)
        self._returns.append(float(episode_return))
        self._successes.append(bool(success))
        ep = EpisodeEnd(
            success=bool(success),
            timesteps=self.timesteps,
            progress=self.timesteps / total_timesteps if total_timesteps > 0 else 0.0,
            returns=tuple(self._returns),
            successes=tuple(self._successes),
        )
        self.last_changes = [c for t in self.tracks.values() if (c := t.update(ep)) is not None]
        if any(isinstance(self.tracks[c.parameter], LessonTrack) for c in self.last_changes):
            # As ML-Agents: a new lesson is judged on its own episodes only.
            self._returns.clear()
            self._successes.clear()
        return bool(self.last_changes)

    def values(self, rng: np.random.Generator) -> dict[str, Any]:
        """The current value of every parameter; samplers and mixed levels are drawn from rng."""
        return {p: t.value(rng, self.timesteps) for p, t in self.tracks.items()}

    def lesson_numbers(self) -> dict[str, int]:
        return {p: t.lesson for p, t in self.tracks.items()}

    def lessons_reached(self) -> dict[str, dict[str, int]]:
        """Per parameter with lessons (not a schedule): the lesson it is in and how many it has."""
        return {
            p: {"lesson": t.lesson, "of": len(t.lessons)} for p, t in self.tracks.items() if isinstance(t, LessonTrack)
        }

    def state_dict(self) -> dict[str, Any]:
        """Plain JSON-serialisable data for a checkpoint."""
        return {
            "version": STATE_VERSION,
            "timesteps": self.timesteps,
            "returns": list(self._returns),
            "successes": list(self._successes),
            "tracks": {p: t.state_dict() for p, t in self.tracks.items()},
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        source = "curriculum state"
        if state.get("version") != STATE_VERSION:
            raise ConfigError([f"version: expected {STATE_VERSION}, got {state.get('version')}"], source)
        tracks = state.get("tracks", {})
        problems = [f"tracks: no state for '{p}'" for p in self.tracks if p not in tracks]
        problems += [
            f"tracks: {unknown_name_message('parameter', p, list(self.tracks))}" for p in tracks if p not in self.tracks
        ]
        for p, t in self.tracks.items():
            if p in tracks:
                try:
                    t.load_state_dict(tracks[p])
                except (KeyError, TypeError, ValueError) as err:
                    problems.append(f"tracks.{p}: {err}")
        if problems:
            raise ConfigError(problems, source)
        self.timesteps = int(state["timesteps"])
        self._returns.clear()
        self._returns.extend(float(x) for x in state["returns"])
        self._successes.clear()
        self._successes.extend(bool(x) for x in state["successes"])


def load_curriculum(path: str | os.PathLike) -> Curriculum:
    """Read a curriculum file; a bad file raises ConfigError naming the file and the field."""
    from boxpush2d.config import read_yaml  # the repo's one YAML reader (bounded, duplicate keys, lines)

    return Curriculum.from_dict(read_yaml(path), str(path))


def _parse(raw: Any, source: str | None) -> tuple[dict[str, ParameterCurriculum], list[Schedule]]:
    if not isinstance(raw, dict):
        raise ConfigError([f"a curriculum file must be a mapping of parameters, got {type(raw).__name__}"], source)
    problems: list[str] = []
    if any(k in raw for k in SECTIONS):
        allowed = SECTIONS + MLAGENTS_SECTIONS
        problems += [unknown_name_message("key", k, allowed) for k in raw if k not in allowed]
        params_raw = raw.get("environment_parameters") or {}
        schedules_raw = raw.get("schedules") or []
    else:
        params_raw, schedules_raw = raw, []
    if not isinstance(params_raw, dict):
        problems.append("environment_parameters: must be a mapping of parameter names")
        params_raw = {}
    if not isinstance(schedules_raw, list):
        problems.append("schedules: must be a list")
        schedules_raw = []

    parameters: dict[str, ParameterCurriculum] = {}
    for name, spec in params_raw.items():
        if not isinstance(name, str) or not name:
            problems.append(f"{name!r}: a parameter name must be a dotted string")
            continue
        try:
            parameters[name] = _parse_parameter(name, spec)
        except ConfigError as err:
            problems += [f"{name}: {p}" for p in err.problems]

    schedules: list[Schedule] = []
    for i, item in enumerate(schedules_raw):
        param = item.get("parameter") if isinstance(item, dict) else None
        where = f"schedules[{i}]" + (f" ({param})" if isinstance(param, str) else "")
        kind = item.get("schedule") if isinstance(item, dict) else None
        if kind not in SCHEDULES:
            problems.append(
                f"{where}: "
                + (
                    unknown_name_message("schedule", kind, list(SCHEDULES))
                    if isinstance(kind, str)
                    else f"needs a 'schedule' key, one of {', '.join(SCHEDULES)}"
                )
            )
            continue
        try:
            schedule = parse_model(SCHEDULES[kind], item)
        except ConfigError as err:
            problems += [f"{where}: {p}" for p in err.problems]
            continue
        if schedule.parameter in parameters or any(s.parameter == schedule.parameter for s in schedules):
            problems.append(f"{where}: parameter '{schedule.parameter}' is already scheduled")
            continue
        schedules.append(schedule)

    if not problems and not parameters and not schedules:
        problems.append("defines no parameters")
    if problems:
        raise ConfigError(problems, source)
    return parameters, schedules


def _parse_parameter(name: str, spec: Any) -> ParameterCurriculum:
    # As ML-Agents: a mapping with `curriculum` is a list of lessons; anything else is one sampler.
    if isinstance(spec, dict) and "curriculum" in spec:
        return parse_model(ParameterCurriculum, spec)
    sampler = parse_model(Sampler, spec)
    return ParameterCurriculum(curriculum=[Lesson(name=name, value=sampler)])
