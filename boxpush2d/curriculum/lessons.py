"""ML-Agents curricula: lessons with completion criteria, and the track that walks them.

Semantics follow ML-Agents' `CompletionCriteriaSettings.need_increment` and
`EnvironmentParameterManager.update_lessons`:

- the measure is computed only once the episode buffer holds at least `min_lesson_length` episodes;
  the buffer is shared by all parameters, holds the last max(min_lesson_length) episodes of the
  file (at least 1) and is emptied whenever any lesson changes;
- `reward`: mean episode return over the buffer; `progress`: timesteps / total timesteps;
  `success_rate` (ours): mean `is_success` over the buffer;
- with `signal_smoothing`, measure = 0.25 * previous smoothed + 0.75 * current, the smoothed value
  starting at 0 and kept across lessons (reward and success_rate; progress is never smoothed);
- the lesson advances when measure > threshold (strictly).

One difference: ML-Agents re-evaluates at every trainer step, so its smoothing converges within a
few steps; here `update` runs once per finished episode, so smoothing acts per episode (and
progress is looked at when an episode ends).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from pydantic import Field, field_validator, model_validator

from boxpush2d.config import Closed, unknown_name_message
from boxpush2d.curriculum.samplers import Sampler

MEASURES = ("reward", "progress", "success_rate")


@dataclass(frozen=True)
class EpisodeEnd:
    """What a track sees at the end of an episode."""

    success: bool
    timesteps: int
    progress: float  # timesteps / total timesteps
    returns: Sequence[float]  # the shared buffer, this episode included
    successes: Sequence[bool]


@dataclass(frozen=True)
class LessonChange:
    parameter: str
    lesson: int
    lesson_name: str
    measure: float | None  # the value that met the criterion (None when time-based)
    value: str  # the new lesson's value, described
    require_reset: bool = False


class CompletionCriteria(Closed):
    measure: str = "reward"
    behavior: str | None = None  # ML-Agents' behaviour name; boxpush2d trains one, so ignored
    threshold: float
    min_lesson_length: Annotated[int, Field(ge=0)] = 0  # [episodes]
    signal_smoothing: bool = True
    require_reset: bool = False  # end the running episodes when this lesson completes

    @field_validator("measure")
    @classmethod
    def _known_measure(cls, v: str) -> str:
        if v not in MEASURES:
            raise ValueError(unknown_name_message("measure", v, list(MEASURES)))
        return v

    @model_validator(mode="after")
    def _fraction_threshold(self) -> CompletionCriteria:
        if self.measure != "reward" and not 0.0 <= self.threshold <= 1.0:
            raise ValueError(f"threshold: must lie in [0, 1] for measure '{self.measure}' (got {self.threshold})")
        return self

    def need_increment(self, ep: EpisodeEnd, smoothed: float) -> tuple[bool, float, float | None]:
        """(advance?, the new smoothed value, the measure compared with the threshold)."""
        if len(ep.returns) < self.min_lesson_length:
            return False, smoothed, None
        if self.measure == "progress":
            return ep.progress > self.threshold, smoothed, ep.progress
        if not ep.returns:
            return False, smoothed, None
        series = ep.returns if self.measure == "reward" else ep.successes
        measure = float(np.mean(np.asarray(series, dtype=float)))
        if self.signal_smoothing:
            measure = 0.25 * smoothed + 0.75 * measure
            smoothed = measure
        return measure > self.threshold, smoothed, measure


class Lesson(Closed):
    name: str
    completion_criteria: CompletionCriteria | None = None
    value: Sampler


class ParameterCurriculum(Closed):
    """`{curriculum: [lessons]}`; every lesson but the last needs completion_criteria."""

    curriculum: Annotated[list[Lesson], Field(min_length=1)]

    @model_validator(mode="after")
    def _chain(self) -> ParameterCurriculum:
        *body, last = self.curriculum
        missing = [f"curriculum[{i}] ({x.name})" for i, x in enumerate(body) if x.completion_criteria is None]
        if missing:
            raise ValueError(f"{', '.join(missing)}: completion_criteria is required on every lesson but the last")
        if last.completion_criteria is not None:
            # ML-Agents warns and ignores it; so do we.
            warnings.warn(
                f"lesson '{last.name}' is the last one; its completion_criteria is ignored",
                stacklevel=2,
            )
        return self

    @property
    def max_lesson_length(self) -> int:
        return max((x.completion_criteria.min_lesson_length for x in self.curriculum[:-1]), default=0)


class LessonTrack:
    """The current lesson of one ML-Agents parameter (a plain value or sampler is one lesson)."""

    def __init__(self, parameter: str, spec: ParameterCurriculum):
        self.parameter = parameter
        self.lessons = spec.curriculum
        self.lesson = 0
        self.smoothed = 0.0  # ML-Agents starts every parameter's smoothed measure at 0

    def value(self, rng: np.random.Generator, timesteps: int) -> Any:
        return self.lessons[self.lesson].value.draw(rng)

    def update(self, ep: EpisodeEnd) -> LessonChange | None:
        if self.lesson == len(self.lessons) - 1:
            return None
        criteria = self.lessons[self.lesson].completion_criteria
        advance, self.smoothed, measure = criteria.need_increment(ep, self.smoothed)
        if not advance:
            return None
        self.lesson += 1
        new = self.lessons[self.lesson]
        return LessonChange(
            self.parameter,
            self.lesson,
            new.name,
            measure,
            new.value.describe(),
            criteria.require_reset,
        )

    def state_dict(self) -> dict[str, Any]:
        return {"lesson": self.lesson, "smoothed": self.smoothed}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        lesson = int(state["lesson"])
        if not 0 <= lesson < len(self.lessons):
            raise ValueError(f"lesson {lesson} is out of range 0..{len(self.lessons) - 1}")
        self.lesson, self.smoothed = lesson, float(state["smoothed"])
