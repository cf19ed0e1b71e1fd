"""Schedules beyond ML-Agents, each written in a curriculum file as one item of `schedules:`.

- exponential: rho(t) = min + (max - min) * (1 - exp(-t / tau)) over timesteps t;
- sequence: each level for `timesteps_per_level`, then (`then: mix`) a random level per draw,
  or (`then: hold`) the last level (the box study's conditions DC and DB);
- adaptive: a difficulty moved by `step` to hold the success rate of the last `window` episodes
  inside `band` = [low, high]: one step harder above high, one easier below low.

Time-based schedules read the timesteps given to the latest `Curriculum.update`.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from boxpush2d.config import Closed
from boxpush2d.curriculum.lessons import EpisodeEnd, LessonChange
from boxpush2d.curriculum.samplers import Plain, as_int

Number = int | float  # ints stay ints, so a schedule of n_obstacles yields ints


class ExponentialSchedule(Closed):
    schedule: Literal["exponential"]
    parameter: str
    min: float  # rho at t = 0
    max: float  # rho as t grows
    tau: Annotated[float, Field(gt=0)]  # [timesteps]
    integer: bool = False  # round to int

    def at(self, timesteps: int) -> float | int:
        rho = self.min + (self.max - self.min) * (1.0 - math.exp(-timesteps / self.tau))
        return as_int(rho) if self.integer else rho


class SequenceSchedule(Closed):
    schedule: Literal["sequence"]
    parameter: str
    levels: Annotated[list[Plain], Field(min_length=1)]
    names: list[str] | None = None  # one per level, for logs; default "level <i>"
    timesteps_per_level: Annotated[int, Field(ge=1)]  # [timesteps]
    then: Literal["mix", "hold"] = "mix"

    @model_validator(mode="after")
    def _names_fit(self) -> SequenceSchedule:
        if self.names is not None and len(self.names) != len(self.levels):
            raise ValueError(f"names: give one per level ({len(self.levels)}), got {len(self.names)}")
        return self

    def phase(self, timesteps: int) -> int:
        """Level index, or len(levels) once mixing."""
        last = len(self.levels) if self.then == "mix" else len(self.levels) - 1
        return min(timesteps // self.timesteps_per_level, last)

    def phase_name(self, phase: int) -> str:
        if phase == len(self.levels):
            return "mix"
        return self.names[phase] if self.names else f"level {phase}"


class AdaptiveSchedule(Closed):
    schedule: Literal["adaptive"]
    parameter: str
    start: Number
    min: Number
    max: Number
    step: Number  # the change that makes the task harder (negative if a smaller value is harder)
    band: tuple[float, float]  # [low, high] success rate to hold
    window: Annotated[int, Field(ge=1)] = 50  # [episodes] since the last change

    @model_validator(mode="after")
    def _consistent(self) -> AdaptiveSchedule:
        if not self.min <= self.start <= self.max:
            raise ValueError(f"start: {self.start} must lie in [min, max] = [{self.min}, {self.max}]")
        if self.step == 0:
            raise ValueError("step: must not be 0")
        low, high = self.band
        if not 0.0 <= low <= high <= 1.0:
            raise ValueError(f"band: need 0 <= low <= high <= 1, got [{low}, {high}]")
        return self

    def at(self, k: int) -> Number:
        """The value k steps from start, kept within [min, max]."""
        return min(max(self.start + k * self.step, self.min), self.max)


Schedule = ExponentialSchedule | SequenceSchedule | AdaptiveSchedule
SCHEDULES: dict[str, type[Schedule]] = {
    "exponential": ExponentialSchedule,
    "sequence": SequenceSchedule,
    "adaptive": AdaptiveSchedule,
}


class ExponentialTrack:
    def __init__(self, spec: ExponentialSchedule):
        self.spec, self.parameter, self.lesson = spec, spec.parameter, 0

    def value(self, rng: np.random.Generator, timesteps: int) -> Any:
        return self.spec.at(timesteps)

    def update(self, ep: EpisodeEnd) -> LessonChange | None:
        return None  # continuous: no lessons

    def state_dict(self) -> dict[str, Any]:
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        pass


class SequenceTrack:
    def __init__(self, spec: SequenceSchedule):
        self.spec, self.parameter, self.lesson = spec, spec.parameter, 0

    def value(self, rng: np.random.Generator, timesteps: int) -> Any:
        levels = self.spec.levels
        return levels[self.lesson] if self.lesson < len(levels) else levels[rng.integers(len(levels))]

    def update(self, ep: EpisodeEnd) -> LessonChange | None:
        phase = self.spec.phase(ep.timesteps)
        if phase == self.lesson:
            return None
        self.lesson = phase
        levels = self.spec.levels
        value = f"one of {levels}" if phase == len(levels) else str(levels[phase])
        return LessonChange(self.parameter, phase, self.spec.phase_name(phase), None, value)

    def state_dict(self) -> dict[str, Any]:
        return {"lesson": self.lesson}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        lesson = int(state["lesson"])
        if not 0 <= lesson <= len(self.spec.levels):
            raise ValueError(f"lesson {lesson} is out of range 0..{len(self.spec.levels)}")
        self.lesson = lesson


class AdaptiveTrack:
    """`lesson` is the number of steps from start (negative when easier than start)."""

    def __init__(self, spec: AdaptiveSchedule):
        self.spec, self.parameter, self.lesson = spec, spec.parameter, 0
        self.recent: deque[bool] = deque(maxlen=spec.window)

    def value(self, rng: np.random.Generator, timesteps: int) -> Any:
        return self.spec.at(self.lesson)

    def update(self, ep: EpisodeEnd) -> LessonChange | None:
        self.recent.append(bool(ep.success))
        if len(self.recent) < self.spec.window:
            return None
        rate = sum(self.recent) / len(self.recent)
        low, high = self.spec.band
        k = self.lesson + 1 if rate > high else self.lesson - 1 if rate < low else self.lesson
        if self.spec.at(k) == self.spec.at(self.lesson):
            return None  # inside the band, or already at a bound
        self.lesson = k
        self.recent.clear()  # judge the new difficulty on its own episodes
        value = self.spec.at(k)
        return LessonChange(self.parameter, k, str(value), rate, str(value))

    def state_dict(self) -> dict[str, Any]:
        return {"lesson": self.lesson, "recent": list(self.recent)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.lesson = int(state["lesson"])
        self.recent = deque((bool(x) for x in state["recent"]), maxlen=self.spec.window)


TRACKS = {
    ExponentialSchedule: ExponentialTrack,
    SequenceSchedule: SequenceTrack,
    AdaptiveSchedule: AdaptiveTrack,
}
