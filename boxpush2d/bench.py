"""`boxpush2d bench`: throughput of the batched vector env against the reference, in one run.

For each ray budget (agent + box rays, `sensors={"agent": {"n_rays": n}, "box": {"n_rays": n}}`),
on the same scenes, seeds, actions and substeps:

- physics-only limit: the time pymunk spends in `Space.step` for those worlds, measured inside a
  batched rollout with the same seeds and actions (so the bodies move and touch exactly as in the
  rollouts timed); env steps per second of that time alone: no sensing, no Python env logic;
- reference: N single envs (`gymnasium.make`) in `gymnasium.vector.SyncVectorEnv`;
- batched: `BatchedVectorEnv` (boxpush2d.envs.vector);
- gym-pusht's PushT (state observations) through SyncVectorEnv, when `gym_pusht` imports;
- PPO training throughput (env steps/s of a short `PPO.learn`, model built beforehand) on SB3's
  DummyVecEnv of Monitor-wrapped single envs (as `make_vec_env`) and on `BatchedVecEnv`;
- memory per env: Python heap after a reset (tracemalloc) and, in the full run, the resident
  memory that a fresh process gains by holding `memory_envs` envs through a 200-step rollout
  (pymunk's own allocations are invisible to tracemalloc).

Actions are drawn before timing; reference and batched runs alternate over several rounds and
the median is kept, so that a busy machine slows both alike.
"""

from __future__ import annotations

import contextlib
import gc
import json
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
    "batched_vs_reference_12": 3.0,  # batched >= 3x reference at 12+12 rays
    "batched_vs_reference_30": 5.0,  # >= 5x at 30+30
    "batched_vs_physics": 0.4,  # batched >= 40% of the physics-only limit
    "ppo_batched_vs_reference": 1.5,
}


@dataclass
class BenchConfig:
    env_id: str = "boxpush2d/Push-v0"
    num_envs: int = 8  # the trainer's default n_envs
    rays: tuple[int, ...] = (12, 30, 60)  # per sensor: agent + box
    steps: int = 500  # vector steps per timed block
    rounds: int = 3  # alternating blocks per method; the median is reported
    seed: int = 0
    ppo_timesteps: int = 4096  # two updates of the config below
    ppo_rounds: int = 3
    # configs/push_sparse.yaml's PPO (the project's training run), one torch thread as the trainer
    ppo: dict[str, Any] = field(
        default_factory=lambda: {"n_steps": 256, "batch_size": 512, "n_epochs": 5, "learning_rate": 3e-4}
    )
    ppo_net: tuple[int, ...] = (256, 256)
    memory_envs: int = 32
    memory_subprocess: bool = True


QUICK = BenchConfig(
    num_envs=4,
    steps=40,
    rounds=1,
    ppo_timesteps=256,
    ppo_rounds=1,
    ppo={"n_steps": 64, "batch_size": 128, "n_epochs": 1, "learning_rate": 3e-4},
    ppo_net=(64, 64),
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


class _SpaceStepTimer:
    """Sums the wall time spent inside pymunk.Space.step while active."""

    def __init__(self):
        import pymunk

        self._cls = pymunk.Space
        self._orig = pymunk.Space.step
        self.seconds = 0.0
        self.calls = 0

    def __enter__(self):
        orig, clock = self._orig, time.perf_counter

        def step(space, dt):
            t0 = clock()
            orig(space, dt)
            self.seconds += clock() - t0
            self.calls += 1

        self._cls.step = step
        return self

    def __exit__(self, *exc):
        self._cls.step = self._orig


def physics_only(make_batched, actions: list[np.ndarray], seed: int) -> tuple[float, float]:
    """(env steps/s of pymunk stepping alone, mean space.step time [us]) for a batched rollout."""
    venv = make_batched()
    venv.reset(seed=seed)
    with _SpaceStepTimer() as timer:
        for a in actions:
            venv.step(a)
    venv.close()
    return len(actions) * len(actions[0]) / timer.seconds, 1e6 * timer.seconds / max(timer.calls, 1)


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
    start = time.perf_counter()
    model.learn(cfg.ppo_timesteps)
    rate = model.num_timesteps / (time.perf_counter() - start)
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
        return BatchedVectorEnv(env_id, k, **kw)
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
    from boxpush2d.physics.raycast import cast_world

    env = gym.make("boxpush2d/Push-v0").unwrapped
    env.reset(seed=0)
    start = time.perf_counter()
    cast_world(env.world, env.sensors["agent"])
    return time.perf_counter() - start


# --------------------------------------------------------------------------------------------
# The run
# --------------------------------------------------------------------------------------------
def run_bench(cfg: BenchConfig, progress=None) -> dict[str, Any]:
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv

    import boxpush2d  # noqa: F401  (registers the ids)
    from boxpush2d.envs.vector import BatchedVectorEnv, make_batched_vec_env

    say = progress or (lambda msg: None)
    result: dict[str, Any] = {"config": asdict(cfg), "rows": []}
    say("ray kernels")
    result["kernel_ready_s"] = kernel_ready_seconds()
    n = cfg.num_envs
    for rays in cfg.rays:
        kw = env_kwargs(rays)

        def reference(kw=kw):
            return gym.vector.SyncVectorEnv([lambda: gym.make(cfg.env_id, **kw) for _ in range(n)])

        def batched(kw=kw):
            return BatchedVectorEnv(cfg.env_id, n, **kw)

        ref, bat = reference(), batched()
        actions = draw_actions(ref.single_action_space, cfg.steps, n, cfg.seed)
        run_block(bat, actions[:5], cfg.seed)  # warm: kernels loaded, first scenes drawn
        ref_rates, bat_rates, phys = [], [], []
        for r in range(cfg.rounds):  # alternating, so that a busy machine slows each alike
            say(f"{rays}+{rays} rays: reference, batched and physics-only, round {r + 1}/{cfg.rounds}")
            ref_rates.append(run_block(ref, actions, cfg.seed))
            bat_rates.append(run_block(bat, actions, cfg.seed))
            phys.append(physics_only(batched, actions, cfg.seed))
        ref.close()
        bat.close()

        def reference_sb3(kw=kw):
            return make_vec_env(cfg.env_id, n_envs=n, seed=cfg.seed, env_kwargs=kw, vec_env_cls=DummyVecEnv)

        def batched_sb3(kw=kw):
            return make_batched_vec_env(cfg.env_id, n, seed=cfg.seed, env_kwargs=kw)

        ppo_ref_rates, ppo_bat_rates = [], []
        for r in range(cfg.ppo_rounds):
            say(f"{rays}+{rays} rays: PPO, round {r + 1}/{cfg.ppo_rounds}")
            ppo_ref_rates.append(ppo_throughput(reference_sb3, cfg))
            ppo_bat_rates.append(ppo_throughput(batched_sb3, cfg))
        ppo_ref, ppo_bat = statistics.median(ppo_ref_rates), statistics.median(ppo_bat_rates)
        say(f"{rays}+{rays} rays: memory")
        row = {
            "rays": f"{rays}+{rays}",
            "physics_only_steps_per_s": statistics.median(p[0] for p in phys),
            "space_step_us": statistics.median(p[1] for p in phys),
            "reference_steps_per_s": statistics.median(ref_rates),
            "batched_steps_per_s": statistics.median(bat_rates),
            "reference_rounds": ref_rates,
            "batched_rounds": bat_rates,
            "physics_only_rounds": [p[0] for p in phys],
            "ppo_reference_steps_per_s": ppo_ref,
            "ppo_batched_steps_per_s": ppo_bat,
            "ppo_reference_rounds": ppo_ref_rates,
            "ppo_batched_rounds": ppo_bat_rates,
            "heap_kib_per_env_reference": python_heap_per_env(reference, n),
            "heap_kib_per_env_batched": python_heap_per_env(batched, n),
        }
        if cfg.memory_subprocess:
            row["rss_kib_per_env_reference"] = rss_per_env("reference", cfg, rays)
            row["rss_kib_per_env_batched"] = rss_per_env("batched", cfg, rays)
        row["batched_vs_reference"] = row["batched_steps_per_s"] / row["reference_steps_per_s"]
        row["batched_vs_physics"] = row["batched_steps_per_s"] / row["physics_only_steps_per_s"]
        row["reference_vs_physics"] = row["reference_steps_per_s"] / row["physics_only_steps_per_s"]
        row["ppo_batched_vs_reference"] = ppo_bat / ppo_ref
        result["rows"].append(row)
    say("PushT")
    result["pusht_steps_per_s"], result["pusht_note"] = pusht_throughput(cfg)
    result["aims"] = _aims(result["rows"])
    return result


def _aims(rows: list[dict[str, Any]]) -> dict[str, Any]:
    by = {r["rays"]: r for r in rows}
    out: dict[str, Any] = {}
    if "12+12" in by:
        v = by["12+12"]["batched_vs_reference"]
        out["batched >= 3x reference at 12+12"] = {"value": v, "met": v >= AIMS["batched_vs_reference_12"]}
    if "30+30" in by:
        v = by["30+30"]["batched_vs_reference"]
        out["batched >= 5x reference at 30+30"] = {"value": v, "met": v >= AIMS["batched_vs_reference_30"]}
    v = min(r["batched_vs_physics"] for r in rows)
    out["batched >= 40% of physics-only (every budget)"] = {"value": v, "met": v >= AIMS["batched_vs_physics"]}
    v = min(r["ppo_batched_vs_reference"] for r in rows)
    out["PPO batched >= 1.5x reference (every budget)"] = {"value": v, "met": v >= AIMS["ppo_batched_vs_reference"]}
    return out


def _command() -> str:
    argv = list(sys.argv)
    if not argv or not argv[0]:
        return "python -c ..."
    head = argv[0]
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
    t = Table(title=f"{cfg['env_id']}, {cfg['num_envs']} envs, env steps/s (median of {cfg['rounds']})")
    for col in ("rays", "physics-only", "reference", "batched", "batched/ref", "batched/physics",
                "ref/physics", "PPO ref", "PPO batched", "PPO ratio"):  # fmt: skip
        t.add_column(col, justify="right")
    for r in result["rows"]:
        t.add_row(
            r["rays"],
            f"{r['physics_only_steps_per_s']:,.0f}",
            f"{r['reference_steps_per_s']:,.0f}",
            f"{r['batched_steps_per_s']:,.0f}",
            f"{r['batched_vs_reference']:.2f}x",
            f"{100 * r['batched_vs_physics']:.1f}%",
            f"{100 * r['reference_vs_physics']:.1f}%",
            f"{r['ppo_reference_steps_per_s']:,.0f}",
            f"{r['ppo_batched_steps_per_s']:,.0f}",
            f"{r['ppo_batched_vs_reference']:.2f}x",
        )
    console.print(t)
    m = Table(title="memory per env [KiB]")
    for col in ("rays", "heap ref", "heap batched", "RSS ref", "RSS batched"):
        m.add_column(col, justify="right")
    for r in result["rows"]:

        def kib(key, r=r):
            v = r.get(key)
            return "-" if v is None else f"{v:,.0f}"

        m.add_row(r["rays"], kib("heap_kib_per_env_reference"), kib("heap_kib_per_env_batched"),
                  kib("rss_kib_per_env_reference"), kib("rss_kib_per_env_batched"))  # fmt: skip
    console.print(m)
    pusht = result.get("pusht_steps_per_s")
    console.print(f"PushT: {pusht:,.0f} env steps/s ({result['pusht_note']})" if pusht else result["pusht_note"])
    console.print(f"ray kernels ready in {result['kernel_ready_s']:.2f} s (compiled on a first run, cached after)")
    for name, aim in result["aims"].items():
        mark = "[green]met[/green]" if aim["met"] else "[red]not met[/red]"
        console.print(f"aim: {name}: {aim['value']:.3g} {mark}")


def bench_main(json_out: Path | None, quick: bool) -> dict[str, Any]:
    """Run the benchmark (`quick`: a ~20 s smoke run), print the table, write JSON if asked."""
    from rich.console import Console

    if json_out is not None and Path(json_out).is_dir():  # say so now, not after the run
        from boxpush2d.errors import BoxPushError

        raise BoxPushError(f"--json {json_out}: is a directory; give a file name")
    console = Console()
    if not console.is_terminal:  # a log or a pipe: keep the table's columns whole
        console = Console(width=160)
    cfg = QUICK if quick else BenchConfig()
    load = list(os.getloadavg())
    started = time.perf_counter()
    with console.status("benchmark") as status:
        result = run_bench(cfg, progress=lambda msg: status.update(msg))
    result["quick"] = quick
    result["wall_s"] = time.perf_counter() - started
    result["command"] = _command()
    result["machine"] = {**_machine(), "load_average_at_start": load}
    print_table(result, console)
    if json_out is not None:
        from boxpush2d.files import write_text_atomic

        write_text_atomic(json_out, json.dumps(result, indent=2) + "\n")
        console.print(f"wrote {json_out}", markup=False, highlight=False)
    return result
