"""Group and per-agent metrics of a shared policy on the multi-agent task, episode by episode."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from boxpush2d.multi import parallel_env

GROUP_COLUMNS = ("success_rate", "delivered_fraction", "return", "steps")  # means over episodes


def evaluate_multi(task: str, env_kwargs: dict[str, Any], act: Callable[[np.ndarray], np.ndarray], episodes: int,
                   seed: int) -> tuple[list[dict[str, Any]], dict[str, float]]:  # fmt: skip
    """`act` maps the live agents' stacked observations to their actions (one shared policy).
    Rows: per episode success (every box delivered), delivered fraction, steps, the mean of the agents'
    returns and each agent's return and collisions; the aggregate is their mean over episodes."""
    env = parallel_env(task, **dict(env_kwargs))
    rows = []
    try:
        for ep in range(episodes):
            obs, _ = env.reset(seed=seed + ep)
            returns = dict.fromkeys(env.possible_agents, 0.0)
            last: dict[str, dict] = {}
            steps = 0
            while env.agents:
                names = list(env.agents)
                actions = act(np.stack([obs[a] for a in names]))
                obs, rew, _, _, infos = env.step(dict(zip(names, actions, strict=True)))
                steps += 1
                for a in names:
                    returns[a] += rew[a]
                    last[a] = infos[a]
            info = next(iter(last.values()))
            row = {"episode": ep, "seed": seed + ep, "success": float(info["delivered"] == info["boxes"]),
                   "delivered_fraction": info["delivered"] / info["boxes"], "steps": steps,
                   "return": float(np.mean(list(returns.values())))}  # fmt: skip
            for a in env.possible_agents:
                row[f"return/{a}"] = returns[a]
                row[f"collisions/{a}"] = last[a]["collisions"]
            rows.append(row)
    finally:
        env.close()
    agg = {k: float(np.mean([r[k] for r in rows])) for k in rows[0] if k not in ("episode", "seed")}
    agg["success_rate"] = agg.pop("success")
    return rows, agg


__all__ = ["GROUP_COLUMNS", "evaluate_multi"]
