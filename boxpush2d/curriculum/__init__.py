"""Curricula outside the env: ML-Agents lessons and samplers, further schedules, an SB3 callback.

Values reach an env only through `BoxPushEnv.set_parameters`, in effect from its next reset.
"""

from boxpush2d.curriculum.core import Curriculum, load_curriculum
from boxpush2d.curriculum.lessons import (
    CompletionCriteria,
    Lesson,
    LessonChange,
    ParameterCurriculum,
)
from boxpush2d.curriculum.samplers import Sampler
from boxpush2d.curriculum.schedules import AdaptiveSchedule, ExponentialSchedule, SequenceSchedule


def __getattr__(name: str):
    # The callback pulls in stable_baselines3 and torch; reading a curriculum file should not.
    if name == "CurriculumCallback":
        from boxpush2d.curriculum.callback import CurriculumCallback

        return CurriculumCallback
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "AdaptiveSchedule",
    "CompletionCriteria",
    "Curriculum",
    "CurriculumCallback",
    "ExponentialSchedule",
    "Lesson",
    "LessonChange",
    "ParameterCurriculum",
    "Sampler",
    "SequenceSchedule",
    "load_curriculum",
]
