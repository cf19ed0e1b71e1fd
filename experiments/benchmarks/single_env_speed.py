"""The single env before and after it became the core with N = 1, side by side in one process.

    PYTHONPATH=. python experiments/benchmarks/single_env_speed.py [ENV_ID ...] [--steps 600] [--rounds 3]
    PYTHONPATH=. python experiments/benchmarks/single_env_speed.py --animate living_room [--style generalist-navigate]

"per-env" is the task class with its own Python step (tests.envs.oracle, what `gymnasium.make` built
before); "core N=1" is `gymnasium.make(id)` now. Each round plays the same seeded random actions
in both (episodes of 200 decisions, so resets are included), alternating. Printed per id: steps
per second of wall time and per CPU second (steps only, resets apart), CPU seconds spent in resets,
and the ratios core / per-env (medians over rounds). With --animate, the animator delivers a catalog
scene twice with each (the registry's entry points switched to the per-env tasks and back): outcome,
steps, the largest pose difference between the two episodes, wall and CPU seconds.
The machine is shared: compare only within a run.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import boxpush2d
from boxpush2d.envs.core import task_class

KWARGS = {"max_steps": 200}


def play(make, steps: int) -> dict[str, float]:
    env = make()
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(steps)]
    wall, cpu, reset_cpu = time.perf_counter(), time.process_time(), 0.0
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            start = time.process_time()
            env.reset()
            reset_cpu += time.process_time() - start
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    env.close()
    return {"wall": steps / wall, "cpu": steps / (cpu - reset_cpu), "reset_cpu": reset_cpu}


def animate(scene: str, style: str, rounds: int = 2) -> None:
    from boxpush2d.animate import Animator
    from boxpush2d.animate.run import resolve_roles
    from boxpush2d.envs.tasks import TASKS
    from boxpush2d.scenes import catalog

    def run(module: str):
        for task in TASKS:
            gym.spec(task.ENV_ID).entry_point = f"{module}:{task.__name__}"
        push, navigate = resolve_roles(None, None, style, lambda msg: None)
        wall, cpu = time.perf_counter(), time.process_time()
        result = Animator(catalog(scene), push, navigate, seed=0).run()
        return result, time.perf_counter() - wall, time.process_time() - cpu

    runs: dict[str, list] = {"per-env": [], "core N=1": []}
    for _ in range(rounds):
        runs["per-env"].append(run("boxpush2d.envs.tasks"))
        runs["core N=1"].append(run("boxpush2d.envs.single"))
    old, new = runs["per-env"][0][0].episode, runs["core N=1"][0][0].episode
    n = min(old.steps, new.steps)
    diff = float(np.abs(np.asarray(old.pose)[: n + 1] - np.asarray(new.pose)[: n + 1]).max())
    for name, v in runs.items():
        print(f"animate {scene} ({style}) {name:9s} success {v[0][0].success}, {v[0][0].episode.steps} steps, "
              f"wall s {[round(r[1], 2) for r in v]}, CPU s {[round(r[2], 2) for r in v]}")  # fmt: skip
    ratio = np.median([r[2] for r in runs["core N=1"]]) / np.median([r[2] for r in runs["per-env"]])
    print(
        f"animate {scene}: largest pose difference {diff:.3g} m/rad over {n} steps; CPU core N=1 / per-env {ratio:.2f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("env_ids", nargs="*", default=["boxpush2d/Push-v0", "boxpush2d/Explore-v0"])
    parser.add_argument("--steps", type=int, default=600)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--animate", metavar="SCENE", help="a catalog scene for the animator instead")
    parser.add_argument("--style", default="generalist-navigate")
    args = parser.parse_args()
    if args.animate:
        animate(args.animate, args.style)
        return
    assert set(args.env_ids) <= set(boxpush2d.ENV_IDS), f"known ids: {boxpush2d.ENV_IDS}"
    for env_id in args.env_ids:
        makers = {
            "per-env": lambda env_id=env_id: task_class(env_id)(**KWARGS),
            "core N=1": lambda env_id=env_id: gym.make(env_id, **KWARGS).unwrapped,
        }
        for make in makers.values():  # warm: the kernels load, the scene caches fill
            play(make, 20)
        runs: dict[str, list[dict[str, float]]] = {k: [] for k in makers}
        for _ in range(args.rounds):
            for name, make in makers.items():
                runs[name].append(play(make, args.steps))
        med = {
            k: {f: float(np.median([r[f] for r in v])) for f in ("wall", "cpu", "reset_cpu")} for k, v in runs.items()
        }
        for name, m in med.items():
            print(f"{env_id} {name:9s} {m['wall']:7.0f} steps/s wall  {m['cpu']:7.0f} steps per CPU-s  "
                  f"{m['reset_cpu']:.3f} CPU-s in resets")  # fmt: skip
        new, old = med["core N=1"], med["per-env"]
        print(f"{env_id} core N=1 / per-env: wall {new['wall'] / old['wall']:.2f}, CPU {new['cpu'] / old['cpu']:.2f}, "
              f"reset CPU {new['reset_cpu'] / max(old['reset_cpu'], 1e-9):.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
