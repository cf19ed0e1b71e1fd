"""What a trained friction policy does, episode by episode: its run's env, the policy's own actions
(deterministic), and per episode whether it succeeded, the share of each command, how near the agent
came to the box and how far the box moved. For reading why a probe fails:

    python experiments/physics_aware/probes/watch_policy.py RUN_DIR [--episodes 10] [--out FILE]

RUN_DIR is a finished run (its model.zip and config.yaml), e.g. one of
experiments/physics_aware/friction_faithful/probes/runs/*.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np


def watch(run: Path, episodes: int, first_seed: int) -> list[str]:
    import boxpush2d  # noqa: F401  (registers the ids)
    from boxpush2d.training.evaluate import load_policy

    env_id, kwargs, policy = load_policy(run, None, None)
    env = gym.make(env_id, **kwargs)
    u = env.unwrapped
    n_actions = env.action_space.n
    lines = [f"# {run}: {env_id}, deterministic, seeds {first_seed}-{first_seed + episodes - 1}",
             "seed success steps command shares (by action index) nearest agent-box [m] box moved [m]"]  # fmt: skip
    for seed in range(first_seed, first_seed + episodes):
        obs, _ = env.reset(seed=seed)
        start = np.array(u.world.pose(u.box_name)[:2])
        counts, nearest, success, steps = np.zeros(n_actions), np.inf, False, 0
        while True:
            a = policy(obs)
            counts[int(np.asarray(a).reshape(-1)[0])] += 1
            obs, _, terminated, truncated, info = env.step(a)
            steps += 1
            gap = np.linalg.norm(np.array(u.world.pose(u.agent_name)[:2]) - np.array(u.world.pose(u.box_name)[:2]))
            nearest = min(nearest, float(gap))
            if terminated or truncated:
                success = bool(info.get("is_success", False))
                break
        moved = float(np.linalg.norm(np.array(u.world.pose(u.box_name)[:2]) - start))
        shares = " ".join(f"{c / steps:.2f}" for c in counts)
        lines.append(f"{seed} {success} {steps} {shares} {nearest:.2f} {moved:.2f}")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--first-seed", type=int, default=10000)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    lines = watch(args.run, args.episodes, args.first_seed)
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out:
        args.out.write_text(f"Made by `python experiments/physics_aware/probes/watch_policy.py {args.run} "
                            f"--episodes {args.episodes} --out {args.out}`\n\n" + text)  # fmt: skip


if __name__ == "__main__":
    main()
