"""Write the training wall-time table of the main README from the runs kept under experiments/.

    python experiments/training_times.py

Replaces what lies between the `training-times:begin` / `training-times:end` markers of README.md.
Each row reads a kept run folder's SB3 progress CSVs (`RunDir.training_seconds`: time/time_elapsed,
summed over the parts of a resumed run), so the time is learning only, without the final evaluation.
"""

from __future__ import annotations

from pathlib import Path

from boxpush2d.files import RunDir

ROOT = Path(__file__).resolve().parents[1]
BEGIN, END = "<!-- training-times:begin -->", "<!-- training-times:end -->"
# (what it trains, the config it was trained from, the kept run folders)
RUNS = (
    ("Push-v0 at its defaults, 5 seeds", "configs/push_sparse.yaml", "experiments/benchmarks/push_sparse/seed_*"),
    (
        "the easy push from pixels, 3 seeds",
        "experiments/benchmarks/pixels/push_easy_camera.yaml",
        "experiments/benchmarks/pixels/seed_*",
    ),
    (
        "generalist push on the furnished_room family",
        "experiments/animation/probes/push_generalist_goal_in_agent.yaml",
        "experiments/animation/probes/push_generalist_goal_in_agent",
    ),
    (
        "its fine-tuning (the push policy shipped before is its 1M checkpoint)",
        "experiments/animation/configs/push_generalist_finetune.yaml",
        "experiments/animation/probes/push_generalist_ft",
    ),
    (
        "then on aisle rooms as well, resumed to 2M steps (the shipped push policy is its 2M checkpoint)",
        "experiments/animation/configs/push_generalist_aisles.yaml",
        "experiments/animation/probes/push_generalist_aisles_2M",
    ),
    (
        "PushCollab-v0, two agents, one shared policy, 3 seeds of 500k steps (on the batched multi-agent core)",
        "configs/push_collab.yaml",
        "experiments/benchmarks/push_collab/seed_*",
    ),
)


def _hm(seconds: float) -> str:
    m = round(seconds / 60)
    return f"{m // 60} h {m % 60:02d} min" if m >= 60 else f"{m} min"


def table() -> str:
    lines = ["| what | config | runs | steps per run | training time per run | steps/s |", "|---|---|---|---|---|---|"]
    for what, config, pattern in RUNS:
        folders = sorted(ROOT.glob(pattern))
        times = [RunDir(f).training_seconds() for f in folders]
        steps = [s[-1] for s, _ in times]
        secs = [t[-1] for _, t in times]
        span = lambda v, fmt: fmt(min(v)) if min(v) == max(v) else f"{fmt(min(v))} - {fmt(max(v))}"  # noqa: E731
        rates = [s / t for s, t in zip(steps, secs, strict=True)]
        lines.append(
            f"| {what} | `{config}` | {len(folders)} | {span(steps, lambda v: f'{v:,.0f}')} | {span(secs, _hm)} "
            f"| {span(rates, lambda v: f'{v:.0f}')} |"
        )
    return (
        "\n".join(lines)
        + "\n\nMade by `python experiments/training_times.py` from the kept run folders (third column's "
        "patterns in the script). Learning time only (SB3's time_elapsed, summed over resumed parts), without "
        "the final evaluation. Most of these runs shared the 2-core machine with other jobs, so a quiet machine "
        "is faster.\n"
    )


def main() -> None:
    readme = ROOT / "README.md"
    text = readme.read_text()
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    readme.write_text(head + BEGIN + "\n" + table() + END + tail)
    print(f"wrote the training times of {readme}")


if __name__ == "__main__":
    main()
