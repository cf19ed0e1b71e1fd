"""Frames per second of the top-down renderer at 512x512, and of the whole MP4 export.

python experiments/benchmarks/render_fps.py --out experiments/benchmarks/render_fps.json
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import gymnasium as gym

import boxpush2d  # noqa: F401
from boxpush2d.episodes import RecordEpisodes
from boxpush2d.render.video import episode_frames, write_video


def record(env_id: str, steps: int):
    env = RecordEpisodes(gym.make(env_id, max_steps=steps), rays=True)
    env.action_space.seed(0)
    env.reset(seed=0)
    done = False
    while not done:
        *_, te, tr, _ = env.step(env.action_space.sample())
        done = te or tr
    return env.episodes[-1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--steps", type=int, default=300)
    args = ap.parse_args()
    rows = []
    for env_id in ("boxpush2d/Push-v0", "boxpush2d/PushDense-v0", "boxpush2d/Explore-v0"):
        ep = record(env_id, args.steps)
        t0 = time.perf_counter()
        n = sum(1 for _ in episode_frames(ep, (512, 512)))
        draw = n / (time.perf_counter() - t0)
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            write_video(episode_frames(ep, (512, 512)), Path(d) / "v.mp4", fps=10)
            export = n / (time.perf_counter() - t0)
        rows.append({"env": env_id, "frames": n, "draw_fps": round(draw, 1), "mp4_export_fps": round(export, 1)})
        print(json.dumps(rows[-1]), flush=True)
    args.out.write_text(json.dumps({"size": [512, 512], "rays": True, "trails": True, "hud": True, "rows": rows},
                                   indent=2) + "\n")  # fmt: skip


if __name__ == "__main__":
    main()
