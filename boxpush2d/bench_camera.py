"""`boxpush2d bench --camera`: throughput of camera envs against the ray env, in one run.

On the batched core (`BatchedVectorEnv`, N worlds), the same scenes, seeds and actions:

- ray env: the task as registered (Push-v0: 12 agent + 12 box rays and the vector parts);
- camera envs: the rays replaced by `sensors.camera` (semantic tags and RGB, 64x64 and 84x84),
  observing the Dict of the image and the task's vector parts without the rays.

Blocks alternate over several rounds and the median is kept, so that a busy machine slows each
alike; the figures are ratios camera / ray of env steps per second. Aim: >= 1/3 at 64x64.
"""

from __future__ import annotations

import statistics
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

AIM_64 = 1 / 3  # camera env >= 1/3 of the ray env's steps/s at 64x64
RAY_PARTS = ("agent_rays", "box_rays")


@dataclass
class CameraBenchConfig:
    env_id: str = "boxpush2d/Push-v0"
    num_envs: int = 8
    steps: int = 500  # vector steps per timed block
    rounds: int = 3
    seed: int = 0
    fov: float = 12.0  # [m]
    cameras: tuple[tuple[str, int], ...] = (("tags", 64), ("rgb", 64), ("tags", 84), ("rgb", 84))


QUICK = CameraBenchConfig(num_envs=4, steps=40, rounds=1, cameras=(("tags", 64), ("rgb", 64)))


def camera_kwargs(env_id: str, channels: str, size: int, fov: float) -> dict[str, Any]:
    """The task's kwargs with its rays replaced by a camera (the other vector parts kept)."""
    import gymnasium as gym

    env = gym.make(env_id).unwrapped
    parts = [p for p in env.config.observation if p not in RAY_PARTS]
    env.close()
    camera = {"size": (size, size), "fov": fov, "channels": channels}
    return {"sensors": {"agent": None, "box": None, "camera": camera}, "observation": parts}


def run_camera_bench(cfg: CameraBenchConfig, progress=None) -> dict[str, Any]:
    import boxpush2d  # noqa: F401  (registers the ids)
    from boxpush2d.bench import draw_actions, run_block
    from boxpush2d.envs.vector import BatchedVectorEnv

    say = progress or (lambda msg: None)
    n = cfg.num_envs
    envs = {"rays 12+12": BatchedVectorEnv(cfg.env_id, n)}
    for channels, size in cfg.cameras:
        kw = camera_kwargs(cfg.env_id, channels, size, cfg.fov)
        envs[f"camera {channels} {size}x{size}"] = BatchedVectorEnv(cfg.env_id, n, **kw)
    actions = draw_actions(envs["rays 12+12"].single_action_space, cfg.steps, n, cfg.seed)
    for venv in envs.values():
        run_block(venv, actions[:5], cfg.seed)  # warm: kernels loaded, first scenes drawn
    rates: dict[str, list[float]] = {name: [] for name in envs}
    for r in range(cfg.rounds):
        for name, venv in envs.items():
            say(f"{name}, round {r + 1}/{cfg.rounds}")
            rates[name].append(run_block(venv, actions, cfg.seed))
    for venv in envs.values():
        venv.close()
    ray = statistics.median(rates["rays 12+12"])
    rows = []
    for name, values in rates.items():
        rate = statistics.median(values)
        rows.append({"env": name, "steps_per_s": rate, "rounds": values, "vs_rays": rate / ray})
    ratio_64 = min((r["vs_rays"] for r in rows if "64x64" in r["env"]), default=float("nan"))
    aims = {"camera >= 1/3 of the ray env at 64x64 (every channel mode)": {"value": ratio_64,
                                                                            "met": ratio_64 >= AIM_64}}  # fmt: skip
    return {"config": asdict(cfg), "rows": rows, "aims": aims}


def print_camera_table(result: dict[str, Any], console) -> None:
    from rich.table import Table

    cfg = result["config"]
    t = Table(title=f"{cfg['env_id']}, batched core, {cfg['num_envs']} envs (median of {cfg['rounds']})")
    for col in ("observation", "env steps/s", "vs rays"):
        t.add_column(col, justify="right")
    for r in result["rows"]:
        t.add_row(r["env"], f"{r['steps_per_s']:,.0f}", f"{r['vs_rays']:.2f}")
    console.print(t)
    for name, aim in result["aims"].items():
        mark = "[green]met[/green]" if aim["met"] else "[red]not met[/red]"
        console.print(f"aim: {name}: {aim['value']:.3g} {mark}")


def camera_bench_main(json_out: Path | None, quick: bool) -> dict[str, Any]:
    from boxpush2d.bench import run_and_report

    return run_and_report(run_camera_bench, QUICK if quick else CameraBenchConfig(), print_camera_table,
                          json_out, quick)  # fmt: skip
