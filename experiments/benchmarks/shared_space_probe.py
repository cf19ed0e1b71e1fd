"""Probe: step N Push-v0 worlds as N Spaces in a loop, or as one Space holding all N side by side.

    PYTHONPATH=. python experiments/benchmarks/shared_space_probe.py [--n 64] [--steps 300]

Both ways build the same scenes (seeded), drive each agent with the same random servo commands and
time only the physics calls (`Space.step`). Prints microseconds per world-step for each and the
largest difference in body poses between the two after the rollout (the shared Space solves the
same equations; only the order of its contact list can differ).
"""

from __future__ import annotations

import argparse
import json
import time

import gymnasium as gym
import numpy as np
import pymunk

import boxpush2d  # noqa: F401  (registers the ids)
from boxpush2d.physics.world import ITERATIONS, World

DT = 0.02


def scenes(n: int, seed: int):
    env = gym.make("boxpush2d/Push-v0").unwrapped
    rng = np.random.default_rng(seed)
    return [env._draw_scene(rng) for _ in range(n)]


def rollout(worlds, spaces, commands) -> tuple[float, np.ndarray]:
    spent = 0.0
    for cmd in commands:
        for w, (vx, vy, om) in zip(worlds, cmd, strict=True):
            w.drive("agent", vx, vy, om)
        t0 = time.perf_counter()
        for s in spaces:
            s.step(DT)
        spent += time.perf_counter() - t0
    poses = np.array([[w.pose(n) for n in w.names] for w in worlds])
    return spent, poses


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=64)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    specs = scenes(args.n, args.seed)
    rng = np.random.default_rng(args.seed)
    commands = rng.uniform(-2.0, 2.0, size=(args.steps, args.n, 3))
    separate = [World(s) for s in specs]
    shared_space = pymunk.Space()
    shared_space.gravity = (0.0, 0.0)
    shared_space.iterations = ITERATIONS
    pitch = 4 * max(max(s.arena.width, s.arena.height) for s in specs)
    shared = [World(s, space=shared_space, offset=(i * pitch, 0.0)) for i, s in enumerate(specs)]
    t_sep, p_sep = rollout(separate, [w.space for w in separate], commands)
    t_sh, p_sh = rollout(shared, [shared_space], commands)
    world_steps = args.n * args.steps
    out = {
        "n": args.n,
        "steps": args.steps,
        "separate_us_per_world_step": 1e6 * t_sep / world_steps,
        "shared_us_per_world_step": 1e6 * t_sh / world_steps,
        "shared_speedup": t_sep / t_sh,
        "max_pose_difference": float(np.max(np.abs(p_sep - p_sh))),
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
