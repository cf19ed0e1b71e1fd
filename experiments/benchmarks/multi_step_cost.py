"""Probe: the cost of one decision of PushCollab-v0 (every agent of one world) against one Push-v0 step,
side by side in one process.

    PYTHONPATH=. python experiments/benchmarks/multi_step_cost.py [--steps 300] [--repeats 2]

Both envs take the same cycling discrete6 actions and reset when an episode ends. Prints ms per
decision, ms per agent-step (a decision over the scene's agents) and their ratio to Push-v0's step.
Absolute times differ between machines and moments: only the ratio of one run compares.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym

import boxpush2d  # noqa: F401 (registers the ids)
import boxpush2d.multi as multi


def multi_step_cost(steps: int) -> tuple[float, int]:
    env = multi.parallel_env()
    env.reset(seed=0)
    started = time.perf_counter()
    for s in range(steps):
        if not env.agents:
            env.reset()
        env.step({a: s % 6 for a in env.agents})
    return (time.perf_counter() - started) / steps, len(env.possible_agents)


def single_step_cost(steps: int) -> float:
    env = gym.make("boxpush2d/Push-v0")
    env.reset(seed=0)
    started = time.perf_counter()
    for s in range(steps):
        _, _, terminated, truncated, _ = env.step(s % 6)
        if terminated or truncated:
            env.reset()
    return (time.perf_counter() - started) / steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args()
    multi_step_cost(20), single_step_cost(20)  # compile the ray kernel, warm the caches
    for _ in range(args.repeats):
        (m, k), s = multi_step_cost(args.steps), single_step_cost(args.steps)
        print(f"PushCollab-v0 ({k} agents): {m * 1e3:.2f} ms/decision, {m * 1e3 / k:.2f} ms/agent-step; "
              f"Push-v0: {s * 1e3:.2f} ms/step; agent-step / Push-v0 step = {m / k / s:.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
