"""`boxpush2d bench`: throughput of the batched core against the single envs, in one run.

For each ray budget (agent + box rays, `sensors={"agent": {"n_rays": n}, "box": {"n_rays": n}}`)
and each batch size N, on the same scenes, seeds, actions and substeps:

- physics-only, both ways: the time spent in Chipmunk's step (timed inside the compiled physics
  steps of a decision, boxpush2d.envs.kernels.physics_decision), as env steps per second of
  that time alone (no sensing, no Python env logic), for N Spaces in a loop (inside the rollout
  of the N single envs) and for one shared Space holding the N worlds (inside the core's rollout);
- core: `BatchedVectorEnv` (boxpush2d.envs.vector on boxpush2d.envs.core);
- single envs: N single envs (`gymnasium.make`) in `gymnasium.vector.SyncVectorEnv`, and one single
  env alone;
- reset share: the part of an episode's time spent resetting its world (scene drawing, validation,
  world building), with the task's own episode length (`max_steps`, truncated: random actions);
- PPO training throughput (env steps/s of a short `PPO.learn`, model built beforehand, timed from
  after learn's first reset, a one-off in a long run) on the core (`vec_env: batched`) and on a free
  VecEnv with the same spaces that does no work (the learner's own ceiling);
- evaluation: episodes per second of `boxpush2d.training.evaluate.evaluate` with a fresh PPO
  policy, batched on the core and one by one in a single env;
- memory per env: Python heap after a reset (tracemalloc) and, in the full run, the resident
  memory that a fresh process gains by holding `memory_envs` envs through a 200-step rollout
  (pymunk's own allocations are invisible to tracemalloc).

Actions are drawn before timing; the ways of stepping alternate over several rounds and the median
is kept, so that a busy machine slows each alike. The `aims` block holds issue 13's aims, each
with its measured value and whether it is met; evaluation against training time is read from the
committed runs of experiments/benchmarks/ppo_time_to_success.py (run from a repository checkout).
"""

from __future__ import annotations

import contextlib
import gc
import json
import math
import os
import platform
import shlex
import statistics
import subprocess
import sys
import time
import tracemalloc
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

AIMS = {
    "core_vs_physics": 0.4,  # the core >= 40% of the physics-only limit (the faster way)
    "core_vs_single_envs": 8.0,  # the core >= 8x N single envs in SyncVectorEnv
    "ppo_vs_ceiling": 0.8,  # PPO on the core >= 80% of PPO on a free env with the same spaces
    "eval_vs_train": 0.2,  # evaluation time <= 20% of training time, on the way to a success target
}


@dataclass
class BenchConfig:
    env_id: str = "boxpush2d/Push-v0"
    num_envs: tuple[int, ...] = (8, 64, 256)
    rays: tuple[int, ...] = (12, 30, 60)  # per sensor: agent + box
    env_steps: int = 4096  # env steps per timed block (vector steps = env_steps / N, at least min_steps)
    min_steps: int = 20
    rounds: int = 2  # alternating blocks per method; the median is reported
    seed: int = 0
    ppo_envs: tuple[int, ...] = (8, 64)
    ppo_timesteps: int = 16384
    ppo_rounds: int = 3  # alternating core and ceiling; the median (one round swung 0.6-0.8 under load)
    # configs/push_sparse.yaml's PPO (the project's training run), one torch thread as the trainer
    ppo: dict[str, Any] = field(
        default_factory=lambda: {"n_steps": 128, "batch_size": 512, "n_epochs": 5, "learning_rate": 3e-4}
    )
    ppo_net: tuple[int, ...] = (256, 256)
    eval_episodes: int = 4
    memory_envs: int = 32
    memory_subprocess: bool = True


QUICK = BenchConfig(
    num_envs=(4,),
    rays=(12,),
    env_steps=160,
    rounds=1,
    ppo_envs=(4,),
    ppo_timesteps=256,
    ppo={"n_steps": 64, "batch_size": 128, "n_epochs": 1, "learning_rate": 3e-4},
    ppo_net=(64, 64),
    eval_episodes=1,
    memory_envs=8,
    memory_subprocess=False,
)


def env_kwargs(n_rays: int) -> dict[str, Any]:
    return {"sensors": {"agent": {"n_rays": n_rays}, "box": {"n_rays": n_rays}}}


# --------------------------------------------------------------------------------------------
# Measurements
# --------------------------------------------------------------------------------------------
def draw_actions(space: gym.Space, steps: int, n: int, seed: int) -> list[np.ndarray]:
    space.seed(seed)
    return [np.stack([space.sample() for _ in range(n)]) for _ in range(steps)]


def run_block(venv, actions: list[np.ndarray], seed: int) -> float:
    """Env steps per second of stepping `venv` through `actions` after a seeded reset."""
    venv.reset(seed=seed)
    start = time.perf_counter()
    for a in actions:
        venv.step(a)
    return len(actions) * len(actions[0]) / (time.perf_counter() - start)


def cores_of(venv) -> list:
    """The batched cores under a vector env: its own, or those of its single envs (each a core of one)."""
    core = getattr(venv, "core", None)
    if core is not None:
        return [core]
    return [e.unwrapped.core for e in venv.envs]


def physics_seconds(venv) -> float:
    """[s] spent inside Chipmunk's step by the cores under `venv` so far (timed in the compiled step)."""
    return float(sum(c.physics_seconds[0] for c in cores_of(venv)))


def timed_rollout(make_venv, actions: list[np.ndarray], seed: int) -> dict[str, float]:
    """One seeded rollout: env steps/s overall and of the time inside Chipmunk's step alone; for a venv
    with a core, also the share of an episode's time spent resetting its world (`reset_share`)."""
    venv = make_venv()
    venv.reset(seed=seed)
    physics = physics_seconds(venv)
    start = time.perf_counter()
    for a in actions:
        venv.step(a)
    wall = time.perf_counter() - start
    physics = physics_seconds(venv) - physics
    steps = len(actions) * len(actions[0])
    out = {"steps_per_s": steps / wall, "physics_steps_per_s": steps / physics}
    core = getattr(venv, "core", None)
    if core is not None:
        out["reset_share"] = reset_share(core, steps / wall)
    venv.close()
    return out


def reset_share(core, steps_per_s: float) -> float:
    """The share of a truncated episode's time that goes into its reset: each world reset on its own
    once (as autoreset does when one episode ends: a new scene drawn and validated, the world rebuilt,
    the batch re-read), against that world's `max_steps` steps at the core's rate. A rollout block
    is shorter than an episode, so it holds no reset to time."""
    start = time.perf_counter()
    for i in range(core.n):
        core.reset([i])
    per_world = (time.perf_counter() - start) / core.n
    episode = float(np.mean(core.max_steps)) / steps_per_s
    return per_world / (per_world + episode)


class FreeVecEnv:
    """An SB3 VecEnv with given spaces that does no work: the learner's own ceiling."""

    def __new__(cls, observation_space, action_space, n: int, episode: int = 600):
        from stable_baselines3.common.vec_env import VecEnv

        class Free(VecEnv):
            def __init__(self):
                super().__init__(n, observation_space, action_space)
                rng = np.random.default_rng(0)
                self._obs = rng.uniform(0, 1, (n, *observation_space.shape)).astype(np.float32)
                self._rew = np.zeros(n, dtype=np.float32)
                self._t = 0

            def reset(self):
                return self._obs.copy()

            def step_async(self, actions):
                pass

            def step_wait(self):
                self._t += 1
                done = np.full(n, self._t % episode == 0)
                infos = [{"terminal_observation": self._obs[i]} if done[i] else {} for i in range(n)]
                return self._obs.copy(), self._rew.copy(), done, infos

            def close(self):
                pass

            def get_attr(self, attr_name, indices=None):
                return [None] * n

            def set_attr(self, attr_name, value, indices=None):
                pass

            def env_method(self, method_name, *args, indices=None, **kwargs):
                return [None] * n

            def env_is_wrapped(self, wrapper_class, indices=None):
                return [False] * n

        return Free()


def eval_episodes_per_s(cfg: BenchConfig, kw: dict[str, Any]) -> dict[str, float]:
    """Episodes/s of `evaluate` with a fresh PPO policy (deterministic, as the trainer evaluates):
    on the batched core (its batched form) and one by one in a single env (the same policy without it)."""
    import torch
    from stable_baselines3 import PPO

    from boxpush2d.envs.vector import make_batched_vec_env
    from boxpush2d.training.evaluate import evaluate, model_policy

    torch.set_num_threads(1)
    venv = make_batched_vec_env(cfg.env_id, 1, seed=cfg.seed, env_kwargs=kw)
    model = PPO("MlpPolicy", venv, seed=cfg.seed, device="cpu", policy_kwargs={"net_arch": list(cfg.ppo_net)})
    venv.close()
    batched = model_policy(model)

    def one_by_one(obs):
        return batched(obs)

    one_by_one.reset, one_by_one.model = batched.reset, model  # type: ignore[attr-defined]
    out = {}
    for name, policy in (("batched", batched), ("one_by_one", one_by_one)):
        start = time.perf_counter()
        evaluate(cfg.env_id, kw, policy, cfg.eval_episodes, seed=10_000)
        out[name] = cfg.eval_episodes / (time.perf_counter() - start)
    return out


def ppo_throughput(make_venv, cfg: BenchConfig) -> float:
    import torch
    from stable_baselines3 import PPO

    torch.set_num_threads(1)
    venv = make_venv()
    model = PPO(
        "MlpPolicy",
        venv,
        seed=cfg.seed,
        device="cpu",
        verbose=0,
        policy_kwargs={"net_arch": list(cfg.ppo_net), "activation_fn": torch.nn.SiLU},
        **cfg.ppo,
    )
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.logger import Logger

    class Clock(BaseCallback):  # starts after learn's first reset: the steady state of a long run
        def _on_training_start(self) -> None:
            self.start = time.perf_counter()

        def _on_step(self) -> bool:
            return True

    clock = Clock()
    model.set_logger(Logger(None, []))  # else SB3 makes a /tmp/SB3-<date> folder per run
    model.learn(cfg.ppo_timesteps, callback=clock)
    rate = model.num_timesteps / (time.perf_counter() - clock.start)
    venv.close()
    return rate


def python_heap_per_env(factory, n: int) -> float:
    """KiB of Python heap per env held by `factory()` after a reset (tracemalloc)."""
    gc.collect()
    tracemalloc.start()
    venv = factory()
    venv.reset(seed=0)
    gc.collect()
    current, _ = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    venv.close()
    del venv
    gc.collect()
    return current / n / 1024


_RSS_PROBE = """
import gc, json, sys
import gymnasium as gym
import numpy as np
import boxpush2d
from boxpush2d.bench import env_kwargs
def rss():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
kind, env_id, n, rays = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
kw = env_kwargs(rays)
def make(k):
    if kind == "batched":
        from boxpush2d.envs.vector import BatchedVectorEnv
        return BatchedVectorEnv(env_id, k, **kw)  # the batched core
    return gym.vector.SyncVectorEnv([lambda: gym.make(env_id, **kw) for _ in range(k)])
def roll(venv, k, steps):
    venv.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(steps):
        venv.step(rng.integers(0, venv.single_action_space.n, k))
roll(make(1), 1, 50)  # imports, kernels, first allocations
gc.collect(); base = rss()
venv = make(n)
roll(venv, n, 200)  # resident memory in a rollout, contact caches included
gc.collect()
print(json.dumps({"kib_per_env": (rss() - base) / n}))
"""


def rss_per_env(kind: str, cfg: BenchConfig, rays: int) -> float | None:
    cmd = [sys.executable, "-c", _RSS_PROBE, kind, cfg.env_id, str(cfg.memory_envs), str(rays)]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, check=True, timeout=300)
        return float(json.loads(out.stdout.strip().splitlines()[-1])["kib_per_env"])
    except (subprocess.SubprocessError, ValueError, KeyError, IndexError):
        return None


def pusht_throughput(cfg: BenchConfig) -> tuple[float | None, str]:
    try:
        import gym_pusht  # noqa: F401
    except Exception as err:  # not installed, or broken beside this pymunk
        return None, f"skipped: gym_pusht does not import ({type(err).__name__}: {err})"
    env_id = "gym_pusht/PushT-v0"
    venv = gym.vector.SyncVectorEnv([lambda: gym.make(env_id, obs_type="state") for _ in range(cfg.num_envs)])
    actions = draw_actions(venv.single_action_space, cfg.steps, cfg.num_envs, cfg.seed)
    rates = [run_block(venv, actions, cfg.seed) for _ in range(cfg.rounds)]
    venv.close()
    return statistics.median(rates), f"{env_id}, obs_type=state, SyncVectorEnv of {cfg.num_envs}"


def kernel_ready_seconds() -> float:
    """Seconds until the ray kernels can run: compiled on a first run, loaded from cache after."""
    from boxpush2d.envs.tasks import PushEnv
    from boxpush2d.physics.raycast import cast_world

    env = PushEnv()  # the per-env task, built with a scene: gymnasium.make's core would load the kernels
    start = time.perf_counter()
    cast_world(env.world, env.sensors["agent"])
    return time.perf_counter() - start


# --------------------------------------------------------------------------------------------
# The run
# --------------------------------------------------------------------------------------------
def run_bench(cfg: BenchConfig, progress=None) -> dict[str, Any]:
    import boxpush2d  # noqa: F401  (registers the ids)
    from boxpush2d.envs.vector import BatchedVectorEnv, make_batched_vec_env

    say = progress or (lambda msg: None)
    result: dict[str, Any] = {"config": asdict(cfg), "rows": [], "ppo": []}
    say("ray kernels")
    result["kernel_ready_s"] = kernel_ready_seconds()
    for rays in cfg.rays:
        kw = env_kwargs(rays)
        for n in cfg.num_envs:

            def single_envs(kw=kw, n=n):
                return gym.vector.SyncVectorEnv([lambda: gym.make(cfg.env_id, **kw) for _ in range(n)])

            def core(kw=kw, n=n):
                return BatchedVectorEnv(cfg.env_id, n, **kw)

            def single(kw=kw):
                return gym.vector.SyncVectorEnv([lambda: gym.make(cfg.env_id, **kw)])

            space = gym.make(cfg.env_id, **kw).action_space
            steps = max(cfg.min_steps, cfg.env_steps // n)
            actions = draw_actions(space, steps, n, cfg.seed)
            one = draw_actions(space, cfg.env_steps // 8, 1, cfg.seed)
            timed_rollout(core, actions[:3], cfg.seed)  # warm: kernels loaded, first scenes drawn
            ref, bat, alone = [], [], []
            for r in range(cfg.rounds):  # alternating, so that a busy machine slows each alike
                say(f"{rays}+{rays} rays, {n} envs: single envs, core, one env; round {r + 1}/{cfg.rounds}")
                ref.append(timed_rollout(single_envs, actions, cfg.seed))
                bat.append(timed_rollout(core, actions, cfg.seed))
                alone.append(timed_rollout(single, one, cfg.seed))

            def med(runs, key):
                return statistics.median(x[key] for x in runs)

            row = {
                "rays": f"{rays}+{rays}",
                "num_envs": n,
                "vector_steps": steps,
                "physics_separate_steps_per_s": med(ref, "physics_steps_per_s"),
                "physics_shared_steps_per_s": med(bat, "physics_steps_per_s"),
                "core_steps_per_s": med(bat, "steps_per_s"),
                "single_envs_steps_per_s": med(ref, "steps_per_s"),
                "single_env_steps_per_s": med(alone, "steps_per_s"),
                "reset_share": med(bat, "reset_share"),
                "core_rounds": [x["steps_per_s"] for x in bat],
                "single_envs_rounds": [x["steps_per_s"] for x in ref],
            }
            say(f"{rays}+{rays} rays, {n} envs: memory")
            row["heap_kib_per_env_single"] = python_heap_per_env(single_envs, n)
            row["heap_kib_per_env_core"] = python_heap_per_env(core, n)
            if cfg.memory_subprocess and n == cfg.num_envs[0]:
                row["rss_kib_per_env_single"] = rss_per_env("reference", cfg, rays)
                row["rss_kib_per_env_core"] = rss_per_env("batched", cfg, rays)
            physics = max(row["physics_separate_steps_per_s"], row["physics_shared_steps_per_s"])
            row["shared_vs_separate_physics"] = row["physics_shared_steps_per_s"] / row["physics_separate_steps_per_s"]
            row["core_vs_physics"] = row["core_steps_per_s"] / physics
            row["core_vs_single_envs"] = row["core_steps_per_s"] / row["single_envs_steps_per_s"]
            result["rows"].append(row)
        say(f"{rays}+{rays} rays: evaluation")
        ev = eval_episodes_per_s(cfg, kw)
        result.setdefault("eval_episodes_per_s", {})[f"{rays}+{rays}"] = ev["batched"]
        result.setdefault("eval_episodes_per_s_one_by_one", {})[f"{rays}+{rays}"] = ev["one_by_one"]
    kw = env_kwargs(cfg.rays[0])
    for n in cfg.ppo_envs:
        probe = BatchedVectorEnv(cfg.env_id, 1, **kw)
        spaces = (probe.single_observation_space, probe.single_action_space)
        probe.close()
        core_rates, free_rates = [], []
        for r in range(cfg.ppo_rounds):
            say(f"PPO, {n} envs, round {r + 1}/{cfg.ppo_rounds}")
            core_rates.append(ppo_throughput(lambda n=n: make_batched_vec_env(cfg.env_id, n, seed=cfg.seed,
                                                                              env_kwargs=kw), cfg))  # fmt: skip
            free_rates.append(ppo_throughput(lambda n=n, sp=spaces: FreeVecEnv(*sp, n), cfg))
        p_core, p_free = statistics.median(core_rates), statistics.median(free_rates)
        result["ppo"].append({"rays": f"{cfg.rays[0]}+{cfg.rays[0]}", "num_envs": n, "ppo_core_steps_per_s": p_core,
                              "ppo_ceiling_steps_per_s": p_free, "ppo_vs_ceiling": p_core / p_free})  # fmt: skip
    result["aims"] = _aims(result)
    return result


def _aims(result: dict[str, Any]) -> dict[str, Any]:
    rows, out = result["rows"], {}
    v = min(r["core_vs_physics"] for r in rows)
    out["core >= 40% of the physics-only limit (every budget and N)"] = {
        "value": v,
        "met": v >= AIMS["core_vs_physics"],
    }
    v = min(r["core_vs_single_envs"] for r in rows)
    out["core >= 8x N single envs in SyncVectorEnv (every budget and N)"] = {
        "value": v, "met": v >= AIMS["core_vs_single_envs"]}  # fmt: skip
    if result["ppo"]:
        v = min(p["ppo_vs_ceiling"] for p in result["ppo"])
        out["PPO on the core >= 0.8 of the learner's ceiling (every N)"] = {
            "value": v,
            "met": v >= AIMS["ppo_vs_ceiling"],
        }
    out["evaluation time <= 0.2 of training time (ppo_time_to_success.py)"] = eval_vs_train()
    return out


def eval_vs_train(folder: Path = Path("experiments/benchmarks")) -> dict[str, Any]:
    """The aim from the committed runs of experiments/benchmarks/ppo_time_to_success.py (it trains to a
    success target, too long for the bench): the largest evaluation / training time of those that
    reached their target; the others are named, since their training time to the target is unknown."""
    ratios, unreached = {}, []
    for path in sorted(folder.glob("ppo_time_to_*.json")):
        r = json.loads(path.read_text())
        if r.get("reached") and r.get("train_seconds_to_target"):
            ratios[path.name] = r["eval_seconds"] / r["train_seconds_to_target"]
        else:
            unreached.append(path.name)
    if not ratios:
        return {
            "value": None,
            "met": None,
            "note": f"no run of ppo_time_to_success.py that reached its target in {folder}",
        }
    v = max(ratios.values())
    note = "from " + ", ".join(f"{k} ({x:.3f})" for k, x in ratios.items())
    if unreached:
        note += "; not reached within their budgets: " + ", ".join(unreached)
    return {"value": v, "met": v <= AIMS["eval_vs_train"], "note": note}


def _command() -> str:
    argv = list(sys.argv)
    if not argv or not argv[0]:
        return "python -c ..."
    head = argv[0]
    if Path(head).name == "__main__.py" and Path(head).parent.name == "boxpush2d":  # python -m boxpush2d
        return shlex.join(["boxpush2d", *argv[1:]])
    if head.endswith(".py"):
        with contextlib.suppress(ValueError):  # another drive (Windows)
            head = os.path.relpath(head)
        return shlex.join(["python", head, *argv[1:]])
    return shlex.join([Path(head).name, *argv[1:]])


def _machine() -> dict[str, Any]:
    import numba
    import pymunk
    import stable_baselines3
    import torch

    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "pymunk": pymunk.version,
        "gymnasium": gym.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "torch": torch.__version__,
        "numba": numba.__version__,
    }


def print_table(result: dict[str, Any], console=None) -> None:
    from rich.console import Console
    from rich.table import Table

    console = console or Console()
    cfg = result["config"]
    t = Table(title=f"{cfg['env_id']}: env steps/s (median of {cfg['rounds']})")
    for col in ("rays", "N", "physics N Spaces", "physics shared", "core", "N single envs", "one env",
                "core/physics", "core/single envs", "reset share", "heap KiB/env core", "heap KiB/env single"):  # fmt: skip
        t.add_column(col, justify="right")
    for r in result["rows"]:
        t.add_row(
            r["rays"], str(r["num_envs"]),
            f"{r['physics_separate_steps_per_s']:,.0f}", f"{r['physics_shared_steps_per_s']:,.0f}",
            f"{r['core_steps_per_s']:,.0f}", f"{r['single_envs_steps_per_s']:,.0f}",
            f"{r['single_env_steps_per_s']:,.0f}", f"{100 * r['core_vs_physics']:.1f}%",
            f"{r['core_vs_single_envs']:.2f}x", f"{100 * r['reset_share']:.1f}%",
            f"{r['heap_kib_per_env_core']:,.0f}", f"{r['heap_kib_per_env_single']:,.0f}",
        )  # fmt: skip
    console.print(t)
    p = Table(title="PPO training env steps/s")
    for col in ("rays", "N", "on the core", "free env (ceiling)", "ratio"):
        p.add_column(col, justify="right")
    for r in result["ppo"]:
        p.add_row(r["rays"], str(r["num_envs"]), f"{r['ppo_core_steps_per_s']:,.0f}",
                  f"{r['ppo_ceiling_steps_per_s']:,.0f}", f"{r['ppo_vs_ceiling']:.2f}")  # fmt: skip
    console.print(p)
    for rays, v in result.get("eval_episodes_per_s", {}).items():
        single = result.get("eval_episodes_per_s_one_by_one", {}).get(rays, math.nan)
        console.print(f"evaluation ({rays} rays, PPO policy, {cfg['eval_episodes']} episodes): {v:.2f} episodes/s "
                      f"batched, {single:.2f} one by one ({v / single:.2f}x)")  # fmt: skip
    console.print(f"ray kernels ready in {result['kernel_ready_s']:.2f} s (compiled on a first run, cached after)")
    for name, aim in result["aims"].items():
        if aim["met"] is None:
            console.print(f"aim: {name}: {aim['note']}")
            continue
        mark = "[green]met[/green]" if aim["met"] else "[red]not met[/red]"
        console.print(f"aim: {name}: {aim['value']:.3g} {mark}")


def bench_main(json_out: Path | None, quick: bool) -> dict[str, Any]:
    """Run the benchmark (`quick`: a ~20 s smoke run), print the table, write JSON if asked."""
    return run_and_report(run_bench, QUICK if quick else BenchConfig(), print_table, json_out, quick)


def run_and_report(run, cfg, printer, json_out: Path | None, quick: bool) -> dict[str, Any]:
    """`run(cfg, progress)` under a status line; the result with its command, machine and load
    printed by `printer(result, console)` and written as JSON if asked (also `bench --camera`)."""
    from rich.console import Console

    if json_out is not None and Path(json_out).is_dir():  # say so now, not after the run
        from boxpush2d.errors import BoxPushError

        raise BoxPushError(f"--json {json_out}: is a directory; give a file name")
    console = Console()
    if not console.is_terminal:  # a log or a pipe: keep the table's columns whole
        console = Console(width=160)
    load = list(os.getloadavg())
    started = time.perf_counter()
    with console.status("benchmark") as status:
        result = run(cfg, progress=lambda msg: status.update(msg))
    result["quick"] = quick
    result["wall_s"] = time.perf_counter() - started
    result["command"] = _command()
    result["machine"] = {**_machine(), "load_average_at_start": load}
    printer(result, console)
    if json_out is not None:
        from boxpush2d.files import write_text_atomic

        write_text_atomic(json_out, json.dumps(result, indent=2) + "\n")
        console.print(f"wrote {json_out}", markup=False, highlight=False)
    return result
