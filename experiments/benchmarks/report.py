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
# the config a file was made with, where its own `config` field names a file that has changed since
MADE_WITH = {"ppo_time_to_90_push_sparse.json": "configs/push_sparse.yaml at f7adffb"}


def section(caption: str, columns: list[str], rows: list[list]) -> list[str]:
    """A captioned Markdown table, set off by blank lines, as the lines of RESULTS.md."""
    head = ["", caption, "", "| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    return head + ["| " + " | ".join(str(v) for v in row) + " |" for row in rows]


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
        config = MADE_WITH.get(name, r["config"])
        lines.append(
            f"| {name} | {config} | {r['target']} | {r['reached']} | {steps} | {secs} | {r['eval_seconds']} "
            f"| {best:.2f} | `{command}` |"
        )
    curves = sorted(HERE.glob("*_curve.json"))
    if curves:
        lines += section(
            "Learning curves over seeds, each run trained by `boxpush2d train` (with its config's curriculum, if any) and "
            "evaluated on the full task (IQM of the seeds' success rates at each evaluation; the first "
            "evaluation where it reaches the target):",
            ["file", "seeds", "target", "IQM timesteps to target", "best IQM", "command"],
            [
                [c.name, r["n_seeds"], r["target"], r["iqm_timesteps_to_target"] or "not reached",
                 f"{r['best_iqm']:.2f}", f"`{r['command']}`"]
                for c in curves
                for r in [json.loads(c.read_text())]
                if "iqm_timesteps_to_target" in r
            ],
        )  # fmt: skip
    fps = HERE / "render_fps.json"
    if fps.exists():
        r = json.loads(fps.read_text())
        lines += section(
            f"Renderer at {r['size'][0]}x{r['size'][1]} with rays, trails and HUD "
            "(`python experiments/benchmarks/render_fps.py --out experiments/benchmarks/render_fps.json`):",
            ["env", "frames", "draw fps", "MP4 export fps (draw + H.264 encode)"],
            [[x["env"], x["frames"], x["draw_fps"], x["mp4_export_fps"]] for x in r["rows"]],
        )
    speedup = HERE / "study_speedup.json"
    if speedup.exists():
        r = json.loads(speedup.read_text())
        w = r["workers"]
        lines += section(
            f"A study of {r['runs']} runs of {r['timesteps_per_run']} timesteps each on local worker processes "
            f"(`{r['command']}`, {r['cpus']} CPUs):",
            ["workers", "wall s", "speed-up over 1"],
            [[n, s, f"{w['1'] / s:.2f}"] for n, s in sorted(w.items())],
        )
    cluster = HERE / "ray_cluster_speedup.json"
    if cluster.exists():
        r = json.loads(cluster.read_text())
        lines += section(
            f"The same study of {r['runs']} runs of {r['timesteps_per_run']} timesteps each on the Ray backend, each "
            f"setup a fresh `ray.cluster_utils` cluster on this machine, its start not counted (`{r['command']}`; "
            f"{r['cpus']} CPUs, load average {r['load_average_at_start'][0]:.1f} at start and "
            f"{r['load_average_at_end'][0]:.1f} at end):",
            ["setup", "nodes that ran runs", "wall s", "speed-up over 1 node of 1 CPU"],
            [
                [name, x["nodes_that_ran"], x["wall_s"], f"{x['speedup_over_1_cpu']:.2f}"]
                for name, x in r["setups"].items()
            ],
        )
    lines += bench_lines(HERE / "bench.json")
    workers = HERE / "core_workers.json"
    if workers.exists():
        r = json.loads(workers.read_text())
        loads = [x["load_before"][0] for x in r["rows"]]
        lines += section(
            f"PPO on the batched core in one process (K = 1) and sharded over K = 2 processes, {r['config']}'s "
            f"PPO, one torch thread, alternated in one run (`{r['command']}`; {r['machine']['cpus']} CPUs, load "
            f"average {min(loads):.1f}-{max(loads):.1f} before the measurements):",
            ["n_envs", "PPO steps/s K = 1", "K = 2", "K = 2 / K = 1 (median; rounds)", "env alone K = 2 / K = 1"],
            [
                [n, x["k1_steps_per_s_median"], x["k2_steps_per_s_median"],
                 f"{x['ratio_k2_over_k1_median']:.2f} ({', '.join(f'{v:.2f}' for v in x['ratio_k2_over_k1_per_round'])})",
                 f"{x['env_alone_ratio_k2_over_k1_median']:.2f}"]
                for n, x in r["summary"].items()
            ],
        )  # fmt: skip
    # core_before_after.py's two files: what each pair of commits changed, then the table of its measure
    for name, unit, caption in (
        ("core_before_after.json", "steps",
         "{env_id} through {face} at two commits ({before}: the Python loop over a decision's physics steps; "
         "{after}: one compiled call), alternated in one run, resets included"),
        ("reset_before_after.json", "resets",
         "{env_id}: one world's reset in a core of N worlds at two commits ({before}; {after}: OpenCV's region "
         "labelling in the dead-end check, bounding-box shortcuts in the overlap checks, a cheaper bool check in "
         "scene validation), alternated in one run"),
        ("core_on_demand.json", "steps",
         "{env_id} through {face} at two commits ({before}; {after}: the normalised energy costs and the "
         "nearest obstacle worked out only when a reward term reads them), alternated in one run, resets included"),
    ):  # fmt: skip
        path = HERE / name
        if not path.exists():
            continue
        r = json.loads(path.read_text())
        text = caption.format(env_id=r["env_id"], face=r["face"], before=r["commits"]["before"][:7],
                              after=r["commits"]["after"][:7])  # fmt: skip
        lines += section(
            f"{text}, median of rounds (`{r['command']}`):",
            ["N", f"before {unit}/s", f"after {unit}/s", "after / before"],
            [[x["num_envs"], f"{x[f'before_{unit}_per_s']:.0f}", f"{x[f'after_{unit}_per_s']:.0f}",
              f"{x['after_vs_before']:.2f}"] for x in r["rows"]],
        )  # fmt: skip
    multi = HERE / "multi_core_speed.json"
    if multi.exists():
        r = json.loads(multi.read_text())
        lines += section(
            f"{r['task']} on the batched multi-agent core (every agent of E envs one slot of one batch) against "
            f"E per-env envs stepped one by one (tests/multi/oracle.py, the implementation before it), alternated "
            f"in one run, median of {r['rounds']} (`{r['command']}`):",
            ["E envs", "core agent-steps/s", "per-env agent-steps/s", "core / per-env"],
            [[x["n_envs"], f"{x['core_agent_steps_per_s']:.0f}", f"{x['per_env_agent_steps_per_s']:.0f}",
              f"{x['core_vs_per_env']:.2f}"] for x in r["rows"]],
        )  # fmt: skip
    lines += ppo_overhead_lines(HERE / "ppo_info_overhead.json")
    lines += reset_cost_lines(sorted(HERE.glob("reset_cost*.json")))
    (HERE / "RESULTS.md").write_text("\n".join(lines) + "\n")


def bench_lines(path: Path) -> list[str]:
    """The tables of `boxpush2d bench --json` (the batched core against the single envs)."""
    if not path.exists():
        return []
    r = json.loads(path.read_text())
    cfg, m = r["config"], r["machine"]
    out = [
        "",
        f"Batched core, {cfg['env_id']} (`{r['command']}`; {m['cpus']} CPUs, load average at start "
        f"{m['load_average_at_start'][0]:.1f}; env steps/s, median of {cfg['rounds']} alternating rounds; "
        "ratios within one run):",
        "",
        "| rays | N | physics N Spaces | physics shared Space | core | N single envs | one env | core / physics "
        "| core / single envs | reset share | heap KiB/env core | heap KiB/env single |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for x in r["rows"]:
        out.append(
            f"| {x['rays']} | {x['num_envs']} | {x['physics_separate_steps_per_s']:,.0f} "
            f"| {x['physics_shared_steps_per_s']:,.0f} | {x['core_steps_per_s']:,.0f} "
            f"| {x['single_envs_steps_per_s']:,.0f} | {x['single_env_steps_per_s']:,.0f} "
            f"| {100 * x['core_vs_physics']:.1f}% | {x['core_vs_single_envs']:.2f}x | {100 * x['reset_share']:.1f}% "
            f"| {x['heap_kib_per_env_core']:,.0f} | {x['heap_kib_per_env_single']:,.0f} |"
        )
    if r["ppo"]:
        out += ["", "| PPO rays | N | on the core | free env, same spaces (ceiling) | ratio |", "|---|---|---|---|---|"]
        out += [
            f"| {p['rays']} | {p['num_envs']} | {p['ppo_core_steps_per_s']:,.0f} | {p['ppo_ceiling_steps_per_s']:,.0f} "
            f"| {p['ppo_vs_ceiling']:.2f} |"
            for p in r["ppo"]
        ]
    evals = r.get("eval_episodes_per_s", {})
    if evals:
        single = r.get("eval_episodes_per_s_one_by_one", {})
        if single:
            n_eval = r["config"]["eval_episodes"]
            out += ["", f"Evaluation, a fresh PPO policy, {n_eval} episodes: " + ", ".join(
                f"{k} rays {v:.2f} episodes/s batched on the core, {single[k]:.2f} one by one in a single env"
                for k, v in evals.items())]  # fmt: skip
        else:  # files from before the batched evaluation
            out += [
                "",
                "Evaluation, random policy: " + ", ".join(f"{k} rays {v:.2f} episodes/s" for k, v in evals.items()),
            ]
    out += ["", "| aim | value | met |", "|---|---|---|"]
    for name, aim in r["aims"].items():
        value = "-" if aim["value"] is None else f"{aim['value']:.3g}"
        met = aim.get("note", "-") if aim["met"] is None else ("met" if aim["met"] else "not met")
        if aim["met"] is not None and aim.get("note"):
            met += f" ({aim['note']})"
        out.append(f"| {name} | {value} | {met} |")
    return out


def ppo_overhead_lines(path: Path) -> list[str]:
    """PPO on the core against its ceiling for two trees side by side (ppo_info_overhead.py)."""
    if not path.exists():
        return []
    r = json.loads(path.read_text())
    cfg = r["config"]
    trees = ", ".join(f"{name} = {rev[:7]}" for name, rev in cfg["trees"].items())
    out = [
        "",
        f"PPO training env steps/s, {cfg['env_id']} {cfg['rays']} rays, {cfg['timesteps']} timesteps per "
        f"measurement, two trees measured back to back ({trees}; `{r['command']}`; load average at start "
        f"{r['load_average_at_start'][0]:.1f}; medians of {cfg['rounds']} rounds, the ratios taken within each round; "
        "`env`: the SB3 adapter alone, read as SB3 and the trainer read it; `trainer`: PPO with the trainer's "
        "per-term means callback):",
    ]
    for clock, unit in (("", "wall second"), ("_cpu", "CPU second of the measuring process")):
        out += [
            "",
            f"| tree | N | env steps per {unit}: env alone | PPO on the core | with the trainer's callback "
            "| free env (ceiling) | core / ceiling | trainer / ceiling |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for name, rows in r["median"].items():
            out += [
                f"| {name} | {n} | {x['env' + clock]:,.0f} | {x['core' + clock]:,.0f} | {x['trainer' + clock]:,.0f} "
                f"| {x['ceiling' + clock]:,.0f} | {x['core_vs_ceiling' + clock]:.2f} "
                f"| {x['trainer_vs_ceiling' + clock]:.2f} |"
                for n, x in rows.items()
            ]
    return out


def reset_cost_lines(paths: list[Path]) -> list[str]:
    """One world's reset on cores of N worlds, one row per measured commit and N."""
    rows = []
    for path in paths:
        r = json.loads(path.read_text())
        rows += [[r["commit"], n, f"{x['reset_ms']:.1f}", f"{x['refresh_ms']:.1f}", f"{x['rest_ms']:.1f}",
                  f"`{r['command']}`"] for n, x in r["rows"].items()]  # fmt: skip
    if not rows:
        return []
    return section(
        f"One world's reset on a core of N worlds ({r['env']}, {r['rays']} rays; median of rounds):",
        ["code", "N", "reset ms", "of it the core's refresh ms", "the rest ms", "command"],
        rows,
    )


if __name__ == "__main__":
    main()
