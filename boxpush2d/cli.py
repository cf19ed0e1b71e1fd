"""The `boxpush2d` command line. User mistakes print a message and exit 2, never a traceback."""

from __future__ import annotations

import functools
import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
import yaml
from rich.console import Console
from rich.table import Table

from boxpush2d.errors import BoxPushError

app = typer.Typer(no_args_is_help=True, add_completion=False, help=__doc__)
scenes_app = typer.Typer(no_args_is_help=True, help="List, show, validate and generate scenes.")
app.add_typer(scenes_app, name="scenes")
out = Console()
err = Console(stderr=True)

EXIT_USER_ERROR = 2


def user_errors(fn):
    """Turn a BoxPushError into its message and exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except BoxPushError as e:
            err.print(f"[bold red]error:[/] {e}", markup=True, highlight=False, soft_wrap=True)
            raise typer.Exit(EXIT_USER_ERROR) from None

    return wrapper


def parse_params(pairs: list[str] | None) -> dict[str, Any]:
    """`key=value` pairs, each value read as YAML (`box_level=6`, `arena=[30, 20]`)."""
    params: dict[str, Any] = {}
    for pair in pairs or []:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise BoxPushError(f"--param '{pair}': expected key=value")
        try:
            params[key.strip()] = yaml.safe_load(value)
        except yaml.YAMLError:
            raise BoxPushError(f"--param '{pair}': the value is not valid YAML") from None
    return params


Params = Annotated[list[str] | None, typer.Option("--param", "-p", help="Generator parameter key=value.")]
Seed = Annotated[int, typer.Option(help="Seed of the generator's RNG.")]


@scenes_app.command("list")
@user_errors
def scenes_list() -> None:
    """Scene families (generated) and catalog scenes (YAML files)."""
    from boxpush2d.scenes import FAMILIES, catalog_names

    table = Table("name", "kind", "description")
    for name, fam in FAMILIES.items():
        table.add_row(name, "family", fam.doc)
    for name in catalog_names():
        table.add_row(name, "catalog", "")
    out.print(table)


@scenes_app.command("show")
@user_errors
def scenes_show(
    scene: Annotated[str, typer.Argument(help="Family name, catalog name or YAML path.")],
    png: Annotated[Path | None, typer.Option(help="Write a picture of the scene.")] = None,
    seed: Seed = 0,
    param: Params = None,
    size: Annotated[int, typer.Option(help="Picture width and height [px].")] = 640,
) -> None:
    """Summarise a scene and optionally draw it."""
    from boxpush2d.scenes import resolve

    spec = resolve(scene, seed, parse_params(param) or None)
    g = spec.goal
    out.print(
        f"{spec.name}: arena {spec.arena.width} x {spec.arena.height} m, {len(spec.agents)} agent(s), "
        f"{len(spec.boxes)} box(es), {len(spec.obstacles)} obstacle(s), {len(spec.floor.zones)} zone(s), "
        f"goal {g.kind if g else 'none'}",
        highlight=False,
    )
    if png is not None:
        from boxpush2d.render.frames import render_scene, save_png

        save_png(render_scene(spec, size=(size, size), title=spec.name), png)
        out.print(f"wrote {png}", highlight=False, soft_wrap=True)


@scenes_app.command("validate")
def scenes_validate(files: Annotated[list[Path], typer.Argument(help="Scene YAML files.")]) -> None:
    """Exit 0 when every file is valid; print each problem and exit 2 otherwise."""
    from boxpush2d.scenes import load

    bad = 0
    for f in files:
        try:
            load(f)
            out.print(f"ok: {f}", highlight=False, soft_wrap=True)
        except BoxPushError as e:
            bad += 1
            err.print(str(e), highlight=False, markup=False, soft_wrap=True)
    if bad:
        raise typer.Exit(EXIT_USER_ERROR)


@scenes_app.command("schema")
@user_errors
def scenes_schema(
    out_file: Annotated[Path | None, typer.Option("--out", help="Write to a file instead of stdout.")] = None,
) -> None:
    """The scene file's JSON Schema, for editor completion."""
    from boxpush2d.scenes.spec import SceneSpec

    text = json.dumps(SceneSpec.model_json_schema(), indent=2)
    if out_file is None:
        sys.stdout.write(text + "\n")
    else:
        from boxpush2d.scenes.io import write_text_atomic

        write_text_atomic(out_file, text + "\n")


@scenes_app.command("generate")
@user_errors
def scenes_generate(
    family: Annotated[str, typer.Argument(help="Scene family.")],
    seed: Seed = 0,
    param: Params = None,
    out_file: Annotated[Path | None, typer.Option("--out", help="Write YAML here (default: stdout).")] = None,
) -> None:
    """Generate one scene of a family and print or save it as YAML."""
    from boxpush2d.scenes import generate, save

    spec = generate(family, seed, parse_params(param))
    if out_file is None:
        sys.stdout.write(spec.to_yaml())
    else:
        save(spec, out_file)
        out.print(f"wrote {out_file}", highlight=False, soft_wrap=True)


@app.command("demo")
@user_errors
def demo(
    out_dir: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("out"),
    study: Annotated[Path | None, typer.Option(help="A study to run (none: scenes only).")] = None,
    workers: Annotated[int | None, typer.Option(help="Parallel runs (default: the cores).")] = None,
    seed: Seed = 0,
    per_family: Annotated[int, typer.Option(help="Scenes drawn per family for validation.")] = 20,
) -> None:
    """The main job: validate and draw every scene family, then run a small study and report it."""
    scenes_sheet(out_dir, seed, per_family)
    if study is None:
        return
    from boxpush2d.ablation.report import report_main
    from boxpush2d.ablation.runner import run_study

    study_dir = run_study(study, out_dir / "study", workers=workers)
    report = report_main(study_dir)
    out.print(f"study results: {study_dir / 'results.sqlite'}", highlight=False, soft_wrap=True)
    out.print(f"report: {report} (figures, videos and viewer.html beside it)", highlight=False, soft_wrap=True)


def scenes_sheet(out_dir: Path, seed: int, per_family: int) -> None:
    """Generate and validate every scene family and draw them with the catalog on one sheet."""
    from boxpush2d.render.frames import render_scene, save_png, sheet
    from boxpush2d.scenes import FAMILIES, catalog, catalog_names, check_scene, generate, save

    frames = []
    table = Table("scene", "kind", "validated", "obstacles")
    for i, name in enumerate(FAMILIES):
        specs = [generate(name, seed + i * 1000 + k) for k in range(per_family)]
        bad = sum(bool(check_scene(s)) for s in specs)
        if bad:
            raise BoxPushError(f"family '{name}': {bad} of {per_family} generated scenes are invalid")
        save(specs[0], out_dir / "scenes" / f"{name}.yaml")
        frames.append(render_scene(specs[0], size=(360, 360), title=name))
        table.add_row(name, "family", f"{per_family}/{per_family}", str(len(specs[0].obstacles)))
    for name in catalog_names():
        spec = catalog(name)
        frames.append(render_scene(spec, size=(360, 360), title=name))
        table.add_row(name, "catalog", "1/1", str(len(spec.obstacles)))
    save_png(sheet(frames, cols=5), out_dir / "scenes.png")
    out.print(table)
    out.print(f"wrote {out_dir / 'scenes.png'} and {out_dir / 'scenes'}/*.yaml", highlight=False, soft_wrap=True)


@app.command("train")
@user_errors
def train_cmd(
    config: Annotated[Path, typer.Argument(help="Run config YAML.")],
    run_dir: Annotated[Path | None, typer.Option(help="Run directory (default runs/<config name>).")] = None,
    seed: Annotated[int | None, typer.Option(help="Override the config's seed.")] = None,
    total_timesteps: Annotated[int | None, typer.Option(help="Override the config's budget.")] = None,
    resume: Annotated[bool, typer.Option(help="Continue from the run's last checkpoint.")] = False,
    progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
) -> None:
    """Train a policy from a run config; writes model, checkpoints, logs and metrics."""
    from boxpush2d.training.config import load_run_config
    from boxpush2d.training.train import train

    cfg = load_run_config(config, {"seed": seed, "total_timesteps": total_timesteps})
    out_dir = run_dir or Path("runs") / config.stem
    train(cfg, out_dir, resume=resume, progress=progress)
    summary = json.loads((out_dir / "summary.json").read_text())
    final = summary["final_eval"]
    out.print(
        f"{out_dir}: {summary['timesteps']:,} steps in {summary['wall_seconds']:.0f} s; "
        f"success rate {float(final['success_rate']):.2f}",
        highlight=False,
        soft_wrap=True,
    )


@app.command("eval")
@user_errors
def eval_cmd(
    models: Annotated[list[Path], typer.Argument(help="Run directories or model .zip files.")],
    env: Annotated[str | None, typer.Option(help="Env id (default: the run's).")] = None,
    scene: Annotated[str | None, typer.Option(help="Scene for the evaluation (default: the run's).")] = None,
    episodes: Annotated[int, typer.Option(help="Episodes per model.")] = 50,
    seed: Annotated[int, typer.Option(help="Seed of the first evaluation scene.")] = 10_000,
    wall: Annotated[float | None, typer.Option(help="Simulated seconds for CPM/TPM/CPT.")] = None,
    json_out: Annotated[Path | None, typer.Option("--json", help="Write results as JSON.")] = None,
    csv_out: Annotated[Path | None, typer.Option("--csv", help="Write per-episode rows as CSV.")] = None,
    algo: Annotated[str | None, typer.Option(help="Algorithm of a bare .zip (ppo, sac, dqn, recurrent_ppo).")] = None,
) -> None:
    """Task metrics of one or more policies on the same scenes and seeds, side by side."""
    from boxpush2d.training.evaluate import evaluate, format_value, load_policy, write_csv

    results, all_rows = {}, []
    for path in models:
        env_id, kwargs, policy = load_policy(path, env, algo)
        if scene is not None:
            kwargs = {**kwargs, "scene": scene}
            kwargs.pop("scene_params", None)
        rows, agg, _ = evaluate(env_id, kwargs, policy, episodes, seed, wall)
        results[str(path)] = {"env": env_id, "aggregate": agg, "episodes": rows}
        all_rows += [{"model": str(path), **r} for r in rows]
    keys = list(next(iter(results.values()))["aggregate"])
    table = Table("metric", *[Path(m).name or m for m in results])
    for k in keys:
        table.add_row(k, *[format_value(r["aggregate"].get(k)) for r in results.values()])
    out.print(table)
    if json_out is not None:
        from boxpush2d.scenes.io import write_text_atomic

        write_text_atomic(json_out, json.dumps(results, indent=2, default=lambda v: None))
    if csv_out is not None:
        write_csv(csv_out, all_rows)


@app.command("record")
@user_errors
def record_cmd(
    model: Annotated[Path, typer.Argument(help="Run directory or model .zip.")],
    out_file: Annotated[Path, typer.Option("--out", help="Trajectory file (.npz) to write.")],
    episodes: Annotated[int, typer.Option(help="Episodes to record.")] = 5,
    env: Annotated[str | None, typer.Option(help="Env id (default: the run's).")] = None,
    seed: Annotated[int, typer.Option(help="Seed of the first episode.")] = 10_000,
    algo: Annotated[str | None, typer.Option(help="Algorithm of a bare .zip.")] = None,
) -> None:
    """Record a policy's episodes (poses, actions, reward terms, contacts, energy, rays) to a file."""
    from boxpush2d.render.trajectory import save_trajectory
    from boxpush2d.training.evaluate import evaluate, load_policy

    env_id, kwargs, policy = load_policy(model, env, algo)
    _, agg, trajectories = evaluate(env_id, kwargs, policy, episodes, seed, rays=True)
    save_trajectory(out_file, trajectories, meta={"model": str(model)})
    out.print(
        f"wrote {out_file}: {episodes} episodes, success rate {agg['success_rate']:.2f}",
        highlight=False,
        soft_wrap=True,
    )


@app.command("video")
@user_errors
def video_cmd(
    inputs: Annotated[list[Path], typer.Argument(help="Trajectory files or run directories.")],
    out_file: Annotated[Path, typer.Option("--out", help="Output .mp4 (H.264) or .gif.")],
    episodes: Annotated[str | None, typer.Option(help="Episode indices, e.g. 0,2,3 (default: all).")] = None,
    fps: Annotated[float, typer.Option(help="Frames per second.")] = 10.0,
    size: Annotated[str, typer.Option(help="Frame size WIDTHxHEIGHT of one episode.")] = "512x512",
    grid: Annotated[bool, typer.Option(help="Episodes (or runs) side by side instead of one after another.")] = False,
    progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
) -> None:
    """Render recorded episodes to a video without a screen."""
    import itertools

    from boxpush2d.render.trajectory import load_trajectory, trajectory_path
    from boxpush2d.render.video import episode_frames, grid_frames, parse_size, write_video

    wh = parse_size(size)
    chosen = []
    for path in inputs:
        eps, _ = load_trajectory(trajectory_path(path))
        index = _parse_indices(episodes, len(eps), path)
        label = path.name if len(inputs) > 1 else None
        chosen += [
            (e, f"{label} #{i}" if label else f"episode {i}")
            for i, e in zip(index, [eps[i] for i in index], strict=True)
        ]
    streams = [episode_frames(e, wh, title=t) for e, t in chosen]
    if grid:
        frames, total = grid_frames(streams), max(len(e.time) for e, _ in chosen)
    else:
        frames, total = itertools.chain(*streams), sum(len(e.time) for e, _ in chosen)
    info = write_video(frames, out_file, fps, total=total, progress=progress)
    note = " (padded by one pixel to even sides for H.264)" if info["padded"] else ""
    out.print(f"wrote {out_file}: {info['frames']} frames of {info['size'][0]}x{info['size'][1]}{note}",
              highlight=False, soft_wrap=True)  # fmt: skip


def _parse_indices(text: str | None, count: int, source: Path) -> list[int]:
    if text is None:
        return list(range(count))
    try:
        index = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise BoxPushError(f"--episodes '{text}': expected indices like 0,2,3") from None
    bad = [i for i in index if not 0 <= i < count]
    if bad:
        raise BoxPushError(f"--episodes: {source} has episodes 0..{count - 1}; no episode {bad[0]}")
    return index


@app.command("ablate")
@user_errors
def ablate_cmd(
    study: Annotated[Path, typer.Argument(help="Study YAML file.")],
    out_dir: Annotated[Path | None, typer.Option("--out", help="Study directory (default studies/<name>).")] = None,
    backend: Annotated[str, typer.Option(help="local (process pool) or ray.")] = "local",
    workers: Annotated[int | None, typer.Option(help="Parallel runs (default: the cores).")] = None,
    address: Annotated[str | None, typer.Option(help="Ray cluster address, e.g. auto.")] = None,
    dry_run: Annotated[bool, typer.Option(help="List the runs and stop.")] = False,
    progress: Annotated[bool, typer.Option(help="Show progress.")] = True,
) -> None:
    """Run a study: variants x seeds, resumable, results in SQLite; then `boxpush2d report`."""
    from boxpush2d.ablation.study import expand, load_study

    spec, base, _ = load_study(study)
    runs = expand(spec, base)
    if dry_run:
        table = Table("run id", "variant", "seed", "timesteps")
        for r in runs:
            table.add_row(r.id, r.variant, str(r.seed), f"{r.config.total_timesteps:,}")
        out.print(table)
        out.print(f"{len(runs)} runs", highlight=False)
        return
    from boxpush2d.ablation.runner import run_study
    from boxpush2d.ablation.store import Store

    directory = run_study(study, out_dir, backend, workers, address, progress)
    with Store(directory / "results.sqlite") as store:
        counts = store.counts()
    out.print(f"{directory}: {counts['done']} done, {counts['failed']} failed of {sum(counts.values())} runs",
              highlight=False, soft_wrap=True)  # fmt: skip
    if counts["failed"]:
        raise typer.Exit(1)


@app.command("report")
@user_errors
def report_cmd(study_dir: Annotated[Path, typer.Argument(help="A study directory made by `boxpush2d ablate`.")]):
    """Statistics, figures, videos and a viewer export of a study: report.md and summary.json."""
    from boxpush2d.ablation.report import report_main

    path = report_main(study_dir)
    out.print(f"wrote {path}", highlight=False, soft_wrap=True)


@app.command("view")
@user_errors
def view_cmd(
    input_path: Annotated[Path, typer.Argument(metavar="INPUT", help="Trajectory file, run or study directory.")],
    host: Annotated[str, typer.Option(help="Address to bind (loopback unless told otherwise).")] = "127.0.0.1",
    port: Annotated[int, typer.Option(help="Port (the next free one if taken).")] = 8080,
    export: Annotated[Path | None, typer.Option(help="Write a self-contained HTML player instead.")] = None,
) -> None:
    """Browse recorded episodes in the browser (viser), or export them as one offline HTML file."""
    from boxpush2d.render.viewer import view_main

    view_main(input_path, host, port, export)


@app.command("animate")
@user_errors
def animate_cmd(
    scene: Annotated[str, typer.Argument(help="Catalog name (living_room, library), scene YAML or family name.")],
    push: Annotated[Path | None, typer.Option(help="Push policy (model.zip or run dir).")] = None,
    navigate: Annotated[Path | None, typer.Option(help="Navigation policy (model.zip or run dir).")] = None,
    style: Annotated[str | None, typer.Option(help="A named set of policies (careful, hasty, scripted, ...).")] = None,
    waypoints: Annotated[
        str, typer.Option(help="on: plan intermediate goals at open places; off: push direct.")
    ] = "on",
    order: Annotated[str | None, typer.Option(help="Comma-separated box names, the order to deliver them.")] = None,
    out_dir: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("out/animate"),
    seed: Annotated[int, typer.Option(help="Seed of the episode (and of a generated scene).")] = 0,
) -> None:
    """Walk to each box and push it to its goal pose: trajectory, MP4, viewer HTML and a one-line summary."""
    from boxpush2d.animate import animate_main

    animate_main(
        scene,
        push=push,
        navigate=navigate,
        style=style,
        waypoints=waypoints,
        order=order,
        out=out_dir,
        seed=seed,
        echo=lambda line: out.print(line, highlight=False, soft_wrap=True, markup=False),
    )


@app.command("bench")
@user_errors
def bench_cmd(
    json_out: Annotated[Path | None, typer.Option("--json", help="Write the results as JSON here.")] = None,
    quick: Annotated[bool, typer.Option(help="A ~20 s smoke run.")] = False,
    camera: Annotated[bool, typer.Option(help="Camera envs against the ray env instead.")] = False,
) -> None:
    """Batched vs reference vector env, the physics-only limit, PPO throughput and memory, as ratios;
    with --camera, the camera envs' throughput against the ray env's."""
    if camera:
        from boxpush2d.bench_camera import camera_bench_main

        camera_bench_main(json_out, quick)
        return
    from boxpush2d.bench import bench_main

    bench_main(json_out, quick)


def main() -> None:
    app()


if __name__ == "__main__":
    main()
