"""`boxpush2d fit SCENE`: fine-tune the generalist policies on randomisations around one authored scene.

Each role that has a policy to start from (the shipped generalist in
experiments/animation/policies/generalist_{push,navigate}/, or `--push-from` / `--navigate-from`)
trains on its own task (Push-v0, Navigate-v0, with its run config's observations, rewards and
hyperparameters) in the scene, with the boxes' start poses and the agent's spawn drawn round the
authored ones at every reset (:mod:`boxpush2d.scenes.jitter`; the agent placed round the box as the
policy's family placed it in training) and the goal kept (the tasks train on the scene's `goal`; the
evaluation animates every box). A role without a policy is played by the scripted stand-in and not
trained.

Between chunks of training, the whole animation (planner, controller, both roles) runs on
`episodes` jittered variants of the scene (the boxes moved and turned, the agent moved round its
authored spawn), on the seeds seed, seed + 1, ...: the same variants at every evaluation. Training
stops when the success rate reaches `target` or the budget [timesteps, all roles together, spent in
whole rollouts] is used. The policies of the best evaluation (the first of equals) are written to
OUT/push and OUT/navigate (model.zip, config.yaml, summary.json), as `boxpush2d train` lays out a
run, so `boxpush2d animate SCENE --push OUT/push --navigate OUT/navigate` and `boxpush2d eval` read
them. Everything is written into a temporary folder beside them first and moved in at the end:
an error or Ctrl-C leaves no half-written result.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import time
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import Field

from boxpush2d.animate.controller import NAVIGATE_ENVS, PUSH_ENVS, Animator, ControllerConfig, RolePolicy
from boxpush2d.animate.run import scripted_role
from boxpush2d.animate.settle import SettleConfig
from boxpush2d.animate.styles import POLICY_DIR
from boxpush2d.config import Closed, parse_model
from boxpush2d.errors import BoxPushError
from boxpush2d.files import RunDir, write_text_atomic
from boxpush2d.scenes.jitter import Jitter, jitter_scene
from boxpush2d.scenes.spec import SceneSpec

ROLES = ("push", "navigate")
ROLE_ENVS = {"push": PUSH_ENVS, "navigate": NAVIGATE_ENVS}
FIT_FILE = "fit.json"
SCRIPTED = "scripted"  # --push-from / --navigate-from: the scripted stand-in plays the role, untrained
# The agent's spawn in training [m from the box, rad of arc away from the goal] where the source's run
# config names none: those of the generalist configs (experiments/animation/configs/*_generalist.yaml).
ROLE_SPAWN = {"push": ((1.0, 2.5), 1.2), "navigate": ((1.5, 8.0), math.pi)}


class FitConfig(Closed):
    budget: Annotated[int, Field(ge=1)] = 200_000  # [timesteps] of training, all roles together
    target: Annotated[float, Field(gt=0, le=1)] = 0.9  # success rate of the animation that ends the fit
    episodes: Annotated[int, Field(ge=1, le=1000)] = 10  # jittered animations per evaluation
    seed: int = 0  # evaluation variants use seeds seed, seed + 1, ...
    eval_every: Annotated[int, Field(ge=1)] = 20_000  # [timesteps], all roles together, between evaluations
    n_envs: Annotated[int, Field(ge=1, le=256)] = 8  # training envs per role
    train_seed: int = 1  # of the training envs and the learner
    jitter: Jitter = Jitter()  # of the evaluated animations (the agent round its authored spawn)
    box_time: Annotated[float, Field(gt=0)] = 240.0  # [s] of simulated time per box (as animate)


def fit_scene(scene: str | Path) -> SceneSpec:
    """The authored scene (YAML file or catalog name), with a box and a box_pose goal."""
    from boxpush2d.scenes import FAMILIES, resolve

    text = str(scene)
    if text in FAMILIES:
        raise BoxPushError(
            f"SCENE '{text}' is a scene family; fit needs one authored scene (a YAML file or a catalog name): "
            f"`boxpush2d scenes generate {text} --out room.yaml` writes one"
        )
    spec = resolve(text)
    if not spec.boxes:
        raise BoxPushError(f"{text}: field 'boxes': the scene has no box; fit needs a box with a box_pose goal")
    if not spec.box_goals():
        raise BoxPushError(
            f"{text}: field 'goal': the scene has no box_pose goal (give 'goal' or 'goals' with kind box_pose)"
        )
    return spec


def policy_source(kind: str, given: str | Path | None) -> Path | None:
    """The policy folder a role starts from: `given`, else the shipped generalist; None (the scripted
    stand-in) for "scripted" or when no generalist is shipped."""
    option = f"--{kind}-from"
    if str(given) == SCRIPTED:
        return None
    if given is None:
        shipped = POLICY_DIR / f"generalist_{kind}"
        return shipped if RunDir(shipped).model.is_file() and RunDir(shipped).config.is_file() else None
    path = Path(given)
    form = "a policy folder holds model.zip and config.yaml, as `boxpush2d train` writes them"
    if not path.exists():
        raise BoxPushError(f"{option} {path}: no such policy folder ({form})")
    if not path.is_dir():
        raise BoxPushError(f"{option} {path}: not a folder; give the folder that holds model.zip ({form})")
    for f in (RunDir(path).model, RunDir(path).config):
        if not f.is_file():
            raise BoxPushError(f"{option} {path}: no {f.name} in {path} ({form})")
    return path


def role_config(kind: str, source: Path, spec: SceneSpec, cfg: FitConfig):
    """The run config of a role's fine-tuning: the source's, on the scene with its spawn jittered."""
    from boxpush2d.training.config import RunConfig, load_run_config

    src = load_run_config(RunDir(source).config)
    if src.env.id not in ROLE_ENVS[kind]:
        raise BoxPushError(
            f"--{kind}-from {source}: trained on '{src.env.id}'; a {kind} policy comes from {' or '.join(ROLE_ENVS[kind])}"
        )
    params = src.env.kwargs.get("scene_params") or {}
    radius, arc = ROLE_SPAWN[kind]  # where the source's config names no family spawn
    spawn = cfg.jitter.model_copy(
        update={
            "agent_spawn_radius": tuple(params.get("agent_spawn_radius", radius)),
            "agent_spawn_arc": float(params.get("agent_spawn_arc", arc)),
        }
    )
    kwargs = {**src.env.kwargs, "scene": spec.model_dump(mode="json"), "scene_params": {},
              "randomize": {"jitter": spawn.model_dump(mode="json")}}  # fmt: skip
    raw = src.model_dump(mode="json")
    # the batched core: the same env, N worlds stepped in one process (several times faster than dummy)
    raw.update(env={"id": src.env.id, "kwargs": kwargs}, n_envs=cfg.n_envs, vec_env="batched", seed=cfg.train_seed,
               total_timesteps=cfg.budget, curriculum=None, eval={**raw["eval"], "every": cfg.budget})  # fmt: skip
    return parse_model(RunConfig, raw, f"the fine-tuning config of {source}")


def evaluate_animation(
    spec: SceneSpec,
    push: RolePolicy,
    navigate: RolePolicy,
    cfg: FitConfig,
    on_episode: Callable[[int], Any] | None = None,
) -> list[dict[str, Any]]:
    """The animation on `cfg.episodes` jittered variants of the scene: one row per episode."""
    controller = ControllerConfig(box_time=cfg.box_time, settle=SettleConfig(enabled=False))  # success = delivered
    rows = []
    for i in range(cfg.episodes):
        seed = cfg.seed + i
        variant = jitter_scene(spec, np.random.default_rng(seed), cfg.jitter)
        for role in (push, navigate):
            if hasattr(role.act, "reset"):
                role.act.reset()
        result = Animator(variant, push, navigate, controller, seed=seed).run()
        rows.append({"seed": seed, "success": result.success, "time": result.time, "failures": result.failures})
        if on_episode is not None:
            on_episode(i + 1)
    return rows


def success_rate(rows: list[dict[str, Any]]) -> float:
    return sum(r["success"] for r in rows) / len(rows)


class _Bar:
    """The rich progress bar: timesteps of the budget, the last and best success rates, what runs now."""

    def __init__(self, total: int, target: float, enabled: bool):
        self.enabled = enabled
        if not enabled:
            return
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        self.bar = Progress(
            TextColumn("[bold]fit"), BarColumn(), TextColumn("{task.completed:,}/{task.total:,} steps"),
            TextColumn("success {task.fields[success]} (target " + f"{target:g})"),
            TextColumn("{task.fields[doing]}"), TimeElapsedColumn(),
        )  # fmt: skip
        self.task = self.bar.add_task("fit", total=total, success="-", doing="")
        self.bar.start()

    def update(self, **fields: Any) -> None:
        if self.enabled:
            self.bar.update(self.task, **fields)

    def stop(self) -> None:
        if self.enabled:
            self.bar.stop()


def _step_callback(bar: _Bar, base: int):
    """Moves the bar with the timesteps of one chunk of one role (`base`: those trained before it)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class Steps(BaseCallback):
        def _on_training_start(self) -> None:
            self.start = self.num_timesteps

        def _on_step(self) -> bool:
            bar.update(completed=base + self.num_timesteps - self.start)
            return True

    return Steps()


def fit(
    scene: str | Path,
    out: str | Path,
    cfg: FitConfig | None = None,
    push_from: str | Path | None = None,
    navigate_from: str | Path | None = None,
    progress: bool = True,
    echo: Callable[[str], Any] = print,
) -> dict[str, Any]:
    """Fine-tune (see the module) and write OUT/<role> for each trained role and OUT/fit.json;
    returns what fit.json holds."""
    from boxpush2d.training.evaluate import model_policy
    from boxpush2d.training.train import Learner

    cfg = cfg or FitConfig()
    spec = fit_scene(scene)
    out = Path(out)
    sources = {"push": policy_source("push", push_from), "navigate": policy_source("navigate", navigate_from)}
    trained = [k for k in ROLES if sources[k] is not None]
    if not trained:
        raise BoxPushError(
            f"no policy to fit: no generalist policies in {POLICY_DIR} yet; pass --push-from or --navigate-from"
        )
    if out.exists() and not out.is_dir():
        raise BoxPushError(f"--out {out}: is a file, not a folder")
    for k in trained:
        if (out / k).exists():
            raise BoxPushError(f"--out {out}: {out / k} already exists; choose another --out or remove it")
    configs = {k: role_config(k, sources[k], spec, cfg) for k in trained}
    for k in ROLES:
        if sources[k] is None and str({"push": push_from, "navigate": navigate_from}[k]) != SCRIPTED:
            echo(f"{k}: no generalist {k} policy shipped yet ({POLICY_DIR / f'generalist_{k}'}); the scripted "
                 f"stand-in plays it and is not trained (pass --{k}-from to fit one)")  # fmt: skip
    made_out = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    staging = out / f".fit-{os.getpid()}.tmp"
    report = None
    learners: dict[str, Any] = {}
    bar = _Bar(cfg.budget, cfg.target, progress)
    started = time.perf_counter()
    try:
        shutil.rmtree(staging, ignore_errors=True)
        for k in trained:
            learners[k] = Learner(configs[k], RunDir(sources[k]).model)
        roles = {
            k: RolePolicy(model_policy(learners[k].model), configs[k].env.id, configs[k].env_kwargs(), f"fit of {sources[k]}")
            if k in learners else scripted_role(k)
            for k in ROLES
        }  # fmt: skip
        used = lambda: sum(x.steps for x in learners.values())  # noqa: E731

        def evaluate() -> list[dict[str, Any]]:
            bar.update(doing=f"evaluating 0/{cfg.episodes}")
            return evaluate_animation(spec, roles["push"], roles["navigate"], cfg,
                                      lambda n: bar.update(doing=f"evaluating {n}/{cfg.episodes}"))  # fmt: skip

        rows = evaluate()
        history = [{"steps": 0, "success_rate": success_rate(rows), "episodes": rows}]
        best = 0
        for k in trained:
            learners[k].save(staging / k)
        bar.update(success=f"{history[0]['success_rate']:.2f}")
        while history[best]["success_rate"] < cfg.target and used() < cfg.budget:
            chunk = min(cfg.eval_every, cfg.budget - used())
            for k in trained:
                bar.update(doing=f"training {k}")
                learners[k].learn(max(1, chunk // len(trained)), _step_callback(bar, used()))
            bar.update(completed=min(used(), cfg.budget))
            rows = evaluate()
            history.append({"steps": used(), "success_rate": success_rate(rows), "episodes": rows})
            if history[-1]["success_rate"] > history[best]["success_rate"]:
                best = len(history) - 1
                for k in trained:
                    learners[k].save(staging / k)
            bar.update(success=f"{history[-1]['success_rate']:.2f} (best {history[best]['success_rate']:.2f})")
        bar.update(doing="done")
        report = _report(spec, scene, sources, trained, cfg, history, best, used(), time.perf_counter() - started)
        for k in trained:
            summary = {**report, "role": k, "source": str(sources[k]), "role_steps": learners[k].steps}
            write_text_atomic(RunDir(staging / k).summary, json.dumps(summary, indent=2) + "\n")
        for k in trained:
            os.replace(staging / k, out / k)
        write_text_atomic(out / FIT_FILE, json.dumps(report, indent=2) + "\n")
    finally:
        bar.stop()
        for learner in learners.values():
            learner.close()
        shutil.rmtree(staging, ignore_errors=True)
        if report is None and made_out and not any(out.iterdir()):
            out.rmdir()  # a failed fit leaves no folder it made
    return report


def _report(spec, scene, sources, trained, cfg, history, best, used, wall) -> dict[str, Any]:
    before, after = history[0]["success_rate"], history[best]["success_rate"]
    return {
        "scene": spec.name,
        "scene_source": str(scene),
        "success_before": before,
        "success_after": after,
        "target": cfg.target,
        "reached": after >= cfg.target,
        "steps_used": used,
        "steps_at_best": history[best]["steps"],
        "budget": cfg.budget,
        "episodes": cfg.episodes,
        "seeds": [cfg.seed, cfg.seed + cfg.episodes - 1],
        "fitted": trained,
        "policies": {k: str(sources[k]) if sources[k] is not None else "scripted" for k in ROLES},
        "wall_seconds": wall,
        "history": [{k: v for k, v in h.items() if k != "episodes"} for h in history],
        "final_failures": [r["failures"] for r in history[best]["episodes"] if not r["success"]],
        "config": cfg.model_dump(mode="json"),
    }


def describe(report: dict[str, Any], out: Path) -> str:
    """The lines `boxpush2d fit` prints at the end."""
    lines = [
        f"{report['scene']}: success {report['success_before']:.2f} -> {report['success_after']:.2f} on "
        f"{report['episodes']} jittered episodes (target {report['target']:g}"
        f"{', reached' if report['reached'] else ', not reached'}); {report['steps_used']:,} training steps "
        f"used (best after {report['steps_at_best']:,}) in {report['wall_seconds']:.0f} s",
    ]
    paths = " ".join(f"--{k} {out / k}" for k in report["fitted"])
    lines.append(f"wrote {', '.join(str(out / k) for k in report['fitted'])} and {out / FIT_FILE}")
    lines.append(f"animate with: boxpush2d animate {report['scene_source']} {paths}")
    return "\n".join(lines)
