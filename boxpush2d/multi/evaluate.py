"""Group and per-agent metrics of a shared policy on the multi-agent task, episode by episode, and the
episodes themselves (every agent and box) for trajectories, videos and the viewer."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from boxpush2d.episodes import Episode
from boxpush2d.episodes.recorder import EpisodeRecorder
from boxpush2d.multi import parallel_env

GROUP_COLUMNS = ("success_rate", "delivered_fraction", "return", "steps")  # means over episodes


def _group_step(names: list[str], live: list[str], actions: np.ndarray, rew: dict, infos: dict,
                width: int) -> tuple[np.ndarray, float, dict[str, Any]]:  # fmt: skip
    """One decision of the group as the recorder takes it: every agent's action side by side (zeros for
    an agent that left), the live agents' mean reward with each term's mean (so the terms still add up
    to the reward), and the contacts of all of them."""
    action = np.zeros((len(names), width))
    for a, act in zip(live, actions, strict=True):
        action[names.index(a)] = np.atleast_1d(act)
    terms = sorted({k for a in live for k in infos[a] if k.startswith("reward/")})
    info: dict[str, Any] = {t: float(np.mean([infos[a].get(t, 0.0) for a in live])) for t in terms}
    first = infos[live[0]]
    info.update(contacts_began=[k for a in live for k in infos[a]["contacts_began"]],
                touching=sorted({k for a in live for k in infos[a]["touching"]}), energy=first["energy"],
                is_success=first["is_success"], targets=0,
                collisions=sum(infos[a]["collisions"] for a in live))  # fmt: skip
    return action.ravel(), float(np.mean([rew[a] for a in live])), info


def evaluate_multi(task: str, env_kwargs: dict[str, Any], act: Callable[[np.ndarray], np.ndarray], episodes: int,
                   seed: int) -> tuple[list[dict[str, Any]], dict[str, float], list[Episode]]:  # fmt: skip
    """`act` maps the live agents' stacked observations to their actions (one shared policy).
    Rows: per episode success (every box delivered), delivered fraction, steps, the mean of the agents'
    returns and each agent's return and collisions; the aggregate is their mean over episodes. The
    episodes hold every agent's and box's poses; their reward is the live agents' mean."""
    env = parallel_env(task, **dict(env_kwargs))
    rows, recorded = [], []
    width = int(np.prod(env.action_space(env.possible_agents[0]).shape or (1,)))
    try:
        for ep in range(episodes):
            obs, _ = env.reset(seed=seed + ep)
            rec = EpisodeRecorder(env.bodies, rays=False)
            rec.state(env)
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
                rec.step(*_group_step(env.possible_agents, names, actions, rew, infos, width))
                rec.state(env)
            info = next(iter(last.values()))
            row = {"episode": ep, "seed": seed + ep, "success": float(info["delivered"] == info["boxes"]),
                   "delivered_fraction": info["delivered"] / info["boxes"], "steps": steps,
                   "return": float(np.mean(list(returns.values())))}  # fmt: skip
            for a in env.possible_agents:
                row[f"return/{a}"] = returns[a]
                row[f"collisions/{a}"] = last[a]["collisions"]
            rows.append(row)
            meta = {"agents": list(env.possible_agents), "return": row["return"], "delivered": info["delivered"],
                    "boxes": info["boxes"]}  # fmt: skip
            recorded.append(rec.episode(env.scene, seed + ep, meta, task, dict(env_kwargs)))
    finally:
        env.close()
    agg = {k: float(np.mean([r[k] for r in rows])) for k in rows[0] if k not in ("episode", "seed")}
    agg["success_rate"] = agg.pop("success")
    return rows, agg, recorded


__all__ = ["GROUP_COLUMNS", "evaluate_multi"]
