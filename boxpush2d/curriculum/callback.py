"""`CurriculumCallback`: drives a `Curriculum` from SB3 training through `set_parameters`.

When values reach the envs:

- at training start every env gets its values and the vector env is reset, because `learn()`
  resets the envs before any callback runs and their first episodes would miss lesson 0;
- after a lesson change every env gets the new values, in effect from its next reset;
- at the end of each episode the env that finished gets a fresh draw when its values differ from
  the last ones it got: samplers and mixed levels are re-drawn per episode, time-based schedules
  follow timesteps. The env has already auto-reset when SB3 reports the end, so a draw applies to
  the episode after the one just begun;
- `require_reset` in a completed lesson resets the vector env at the end of the rollout (a reset
  inside a rollout would break SB3's buffer of observations).

Finished episodes are read from `info["episode"]`, which SB3's Monitor writes (`make_vec_env`
wraps every env in one); the success flag is `info["is_success"]`.
"""

from __future__ import annotations

import csv
import warnings
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from boxpush2d.curriculum.core import Curriculum
from boxpush2d.curriculum.lessons import LessonChange
from boxpush2d.files import RunDir

CSV_NAME = RunDir.CURRICULUM_CSV
CSV_COLUMNS = ("timesteps", "parameter", "lesson", "lesson_name", "measure", "value")


class CurriculumCallback(BaseCallback):
    def __init__(self, curriculum: Curriculum, log_path: Path | None = None, seed: int = 0, verbose: int = 0):
        super().__init__(verbose)
        self.curriculum = curriculum
        self.csv_path = Path(log_path) / CSV_NAME if log_path is not None else None
        self.rng = np.random.default_rng(seed)
        self._sent: list[dict[str, Any] | None] = []
        self._total = 0
        self._must_reset = False
        self._warned = False

    # --- SB3 hooks --------------------------------------------------------------------------
    def _on_training_start(self) -> None:
        self._total = int(self.locals["total_timesteps"])
        if self.csv_path is not None and not self.csv_path.exists():
            self.csv_path.parent.mkdir(parents=True, exist_ok=True)
            with self.csv_path.open("w", newline="") as f:
                csv.writer(f).writerow(CSV_COLUMNS)
        n = self.training_env.num_envs
        self._sent = [None] * n
        self._push(range(n))
        self._reset_envs()
        self._record_lessons()

    def _on_step(self) -> bool:
        changed = False
        finished = []
        infos = self.locals["infos"]
        for i in np.flatnonzero(self.locals["dones"]).tolist():  # the finished envs only
            info = infos[i]
            episode = info.get("episode")
            if episode is None:
                if not self._warned:
                    warnings.warn(
                        "CurriculumCallback: an episode ended without info['episode']; wrap the "
                        "envs in stable_baselines3's Monitor (make_vec_env does)",
                        stacklevel=2,
                    )
                    self._warned = True
                continue
            success = bool(info.get("is_success", False))
            if self.curriculum.update(float(episode["r"]), success, self.num_timesteps, self._total):
                changed = True
                self._log_changes(self.curriculum.last_changes)
            finished.append(i)
        self._push(range(len(self._sent)) if changed else finished, only_if_new=not changed)
        return True

    def _on_rollout_end(self) -> None:
        if self._must_reset:
            self._must_reset = False
            self._reset_envs()
        self._record_lessons()

    # --- helpers ----------------------------------------------------------------------------
    def _push(self, indices: Iterable[int], only_if_new: bool = False) -> None:
        for i in indices:
            values = self.curriculum.values(self.rng)  # one draw per env
            if only_if_new and values == self._sent[i]:
                continue
            self.training_env.env_method("set_parameters", values, indices=[i])
            self._sent[i] = values

    def _reset_envs(self) -> None:
        model = self.model
        model._last_obs = self.training_env.reset()
        model._last_episode_starts = np.ones((self.training_env.num_envs,), dtype=bool)
        normalize = model.get_vec_normalize_env()
        if normalize is not None:  # off-policy learners keep the unnormalised observation too
            model._last_original_obs = normalize.get_original_obs()

    def _record_lessons(self) -> None:
        for p, n in self.curriculum.lesson_numbers().items():
            self.logger.record(f"curriculum/{p}", n)

    def _log_changes(self, changes: list[LessonChange]) -> None:
        self._must_reset |= any(c.require_reset for c in changes)
        for c in changes:
            if self.verbose:
                print(f"curriculum: {c.parameter} -> lesson {c.lesson} ({c.lesson_name}) at {self.num_timesteps}")
        if self.csv_path is None:
            return
        with self.csv_path.open("a", newline="") as f:
            writer = csv.writer(f)
            for c in changes:
                measure = "" if c.measure is None else c.measure
                writer.writerow([self.num_timesteps, c.parameter, c.lesson, c.lesson_name, measure, c.value])
