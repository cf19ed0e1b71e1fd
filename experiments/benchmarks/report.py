"""Write RESULTS.md from the benchmark JSON files in this folder (no number is typed by hand).

python experiments/benchmarks/report.py
"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).parent
COMMANDS = {
    "ppo_time_to_90_push_easy.json": "python experiments/benchmarks/ppo_time_to_success.py configs/push_easy.yaml "
    "--target 0.9 --budget 200000 --out experiments/benchmarks/ppo_time_to_90_push_easy.json",
    # made with configs/push_sparse.yaml as it was at commit f7adffb, before the recipe of push_recipe/
    "ppo_time_to_90_push_sparse.json": "git show f7adffb:configs/push_sparse.yaml > /tmp/push_sparse_f7adffb.yaml && "
    "python experiments/benchmarks/ppo_time_to_success.py /tmp/push_sparse_f7adffb.yaml "
    "--target 0.9 --budget 400000 --chunk 50000 --episodes 50 "
    "--out experiments/benchmarks/ppo_time_to_90_push_sparse.json",
}


def main() -> None:
    lines = [
        "# Benchmark results",
        "",
        "Written by `python experiments/benchmarks/report.py` from the JSON files beside it; each row names",
        "the command that produced its file. Times are wall-clock seconds of training on this 2-core machine",
        "(one torch thread, envs in one process); evaluation time is counted apart.",
        "",
        "| file | config | target | reached | timesteps | train s | eval s | best success | command |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, command in COMMANDS.items():
        path = HERE / name
        if not path.exists():
            continue
        r = json.loads(path.read_text())
        best = max(p["success_rate"] for p in r["curve"])
        steps = r["timesteps_to_target"] if r["reached"] else f"> {r['curve'][-1]['timesteps']}"
        secs = r["train_seconds_to_target"] if r["reached"] else f"> {r['curve'][-1]['train_seconds']}"
        lines.append(
            f"| {name} | {r['config']} | {r['target']} | {r['reached']} | {steps} | {secs} | {r['eval_seconds']} "
            f"| {best:.2f} | `{command}` |"
        )
    fps = HERE / "render_fps.json"
    if fps.exists():
        r = json.loads(fps.read_text())
        lines += [
            "",
            f"Renderer at {r['size'][0]}x{r['size'][1]} with rays, trails and HUD "
            "(`python experiments/benchmarks/render_fps.py --out experiments/benchmarks/render_fps.json`):",
            "",
            "| env | frames | draw fps | MP4 export fps (draw + H.264 encode) |",
            "|---|---|---|---|",
        ]
        lines += [f"| {x['env']} | {x['frames']} | {x['draw_fps']} | {x['mp4_export_fps']} |" for x in r["rows"]]
    speedup = HERE / "study_speedup.json"
    if speedup.exists():
        r = json.loads(speedup.read_text())
        w = r["workers"]
        lines += [
            "",
            f"A study of {r['runs']} runs of {r['timesteps_per_run']} timesteps each on local worker processes "
            f"(`{r['command']}`, {r['cpus']} CPUs):",
            "",
            "| workers | wall s | speed-up over 1 |",
            "|---|---|---|",
        ]
        lines += [f"| {n} | {s} | {w['1'] / s:.2f} |" for n, s in sorted(w.items())]
    (HERE / "RESULTS.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
