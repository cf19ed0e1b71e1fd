"""The `boxpush2d` command line. User mistakes print a message and exit 2, never a traceback."""

from __future__ import annotations

import functools
import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from boxpush2d.config import parse_yaml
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
            err.print(f"[bold red]error:[/] {escape(str(e))}", markup=True, highlight=False, soft_wrap=True)
            raise typer.Exit(EXIT_USER_ERROR) from None

    return wrapper


def say(text: str) -> None:
    """Print a line that may hold user text (paths, names) literally: no markup, no highlighting."""
    out.print(text, markup=False, highlight=False, soft_wrap=True)


def parse_params(pairs: list[str] | None) -> dict[str, Any]:
    """`key=value` pairs, each value read as YAML (`box_level=6`, `arena=[30, 20]`)."""
    params: dict[str, Any] = {}
    for pair in pairs or []:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise BoxPushError(f"--param '{pair}': expected key=value")
        params[key.strip()] = parse_yaml(value, f"--param '{pair}'")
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
        table.add_row(Text(name), "catalog", "")
    out.print(table)


@scenes_app.command("show")
@user_errors
def scenes_show(
    scene: Annotated[str, typer.Argument(help="Family name, catalog name or YAML path.")],
    png: Annotated[Path | None, typer.Option(help="Write a picture of the scene.")] = None,
    seed: Seed = 0,
    param: Params = None,
    size: Annotated[int, typer.Option(help="The picture fits in SIZE x SIZE pixels.")] = 640,
    look: Annotated[
        str, typer.Option(help="clean: the arena at its own aspect ratio; debug: the study view.")
    ] = "clean",
    names: Annotated[bool, typer.Option("--names/--no-names", help="Object names on the objects.")] = True,
    scale_bar: ScaleBar = None,
) -> None:
    """Summarise a scene and optionally draw it."""
    from boxpush2d.scenes import resolve

    spec = resolve(scene, seed, parse_params(param) or None)
    g = spec.goal
    out.print(
        f"{spec.name}: arena {spec.arena.width} x {spec.arena.height} m, {len(spec.agents)} agent(s), "
        f"{len(spec.boxes)} box(es), {len(spec.obstacles)} obstacle(s), {len(spec.floor.zones)} zone(s), "
        f"goal {g.kind if g else 'none'}",
        markup=False,
        highlight=False,
    )
    if png is not None:
        from boxpush2d.config import MAX_IMAGE_SIDE
        from boxpush2d.render.frames import render_scene, save_png

        if not 16 <= size <= MAX_IMAGE_SIDE:
            raise BoxPushError(f"--size {size}: the picture's side must be 16 to {MAX_IMAGE_SIDE} pixels")
        if png.is_dir():
            raise BoxPushError(f"--png {png}: is a directory; give a file name such as scene.png")
        style = chosen_look(look, names=names, scale_bar=scale_bar)
        save_png(render_scene(spec, size=(size, size), title=spec.name, look=style), png)
        say(f"wrote {png}")


@scenes_app.command("validate")
def scenes_validate(
    files: Annotated[list[Path], typer.Argument(help="Scene YAML files.")],
    tasks: Annotated[bool, typer.Option(help="Also build every task's env on the scene and say which suit it.")] = True,
) -> None:
    """Exit 0 when every file is valid and some task can run it; print each problem and exit 2 otherwise."""
    from boxpush2d.scenes import load
    from boxpush2d.scenes.suitability import task_fit

    bad = 0
    for f in files:
        try:
            spec = load(f)
        except BoxPushError as e:
            bad += 1
            err.print(str(e), highlight=False, markup=False, soft_wrap=True)
            continue
        if not tasks:
            say(f"ok: {f}")
            continue
        fit = task_fit(spec)
        suits = [k for k, v in fit.items() if v is None]
        if suits:
            say(f"ok: {f} (suits {', '.join(suits)})")
            continue
        bad += 1
        reasons = "\n".join(f"  - {k}: {v}" for k, v in fit.items())
        err.print(f"{f}: valid, but no task can run it:\n{reasons}", highlight=False, markup=False, soft_wrap=True)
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
        from boxpush2d.files import write_text_atomic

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
        say(f"wrote {out_file}")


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
    say(f"study results: {study_dir / 'results.sqlite'}")
    say(f"report: {report} (figures, videos and viewer.html beside it)")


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
    say(f"wrote {out_dir / 'scenes.png'} and {out_dir / 'scenes'}/*.yaml")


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
    from boxpush2d.files import RunDir

    summary = json.loads(RunDir(out_dir).summary.read_text())
    final = summary["final_eval"]
    out.print(
        f"{out_dir}: {summary['timesteps']:,} steps in {summary['wall_seconds']:.0f} s; "
        f"success rate {float(final['success_rate']):.2f}",
        markup=False,
        highlight=False,
        soft_wrap=True,
    )


@app.command("eval")
@user_errors
def eval_cmd(
    models: Annotated[list[Path], typer.Argument(help="Run directories or model .zip files.")],
    env: Annotated[str | None, typer.Option(help="Env id (default: the run's).")] = None,
    scene: Annotated[str | None, typer.Option(help="Scene for the evaluation (default: the run's).")] = None,
    episodes: Annotated[int, typer.Option(min=1, max=100_000, help="Episodes per model.")] = 50,
    seed: Annotated[int, typer.Option(help="Seed of the first evaluation scene.")] = 10_000,
    wall: Annotated[float | None, typer.Option(help="Simulated seconds for CPM/TPM/CPT.")] = None,
    json_out: Annotated[Path | None, typer.Option("--json", help="Write results as JSON.")] = None,
    csv_out: Annotated[Path | None, typer.Option("--csv", help="Write per-episode rows as CSV.")] = None,
    algo: Annotated[str | None, typer.Option(help="Algorithm of a bare .zip (ppo, sac, dqn, recurrent_ppo).")] = None,
) -> None:
    """Task metrics of one or more policies on the same scenes and seeds, side by side."""
    from boxpush2d.multi import is_multi
    from boxpush2d.training.evaluate import evaluate, format_value, load_policy, write_csv

    results, all_rows = {}, []
    for path in models:
        env_id, kwargs, policy = load_policy(path, env, algo)
        if scene is not None:
            kwargs = {**kwargs, "scene": scene}
            kwargs.pop("scene_params", None)
        if is_multi(env_id):  # the shared policy acts for every agent; group and per-agent metrics
            from boxpush2d.multi.evaluate import evaluate_multi

            rows, agg, _ = evaluate_multi(env_id, kwargs, policy, episodes, seed)
        else:
            rows, agg, _ = evaluate(env_id, kwargs, policy, episodes, seed, wall)
        results[str(path)] = {"env": env_id, "aggregate": agg, "episodes": rows}
        all_rows += [{"model": str(path), **r} for r in rows]
    keys = list(next(iter(results.values()))["aggregate"])
    table = Table("metric", *[escape(Path(m).name or m) for m in results])
    for k in keys:
        table.add_row(Text(k), *[Text(format_value(r["aggregate"].get(k))) for r in results.values()])
    out.print(table)
    if json_out is not None:
        from boxpush2d.files import write_text_atomic

        write_text_atomic(json_out, json.dumps(results, indent=2, default=lambda v: None))
    if csv_out is not None:
        write_csv(csv_out, all_rows)


@app.command("record")
@user_errors
def record_cmd(
    model: Annotated[Path, typer.Argument(help="Run directory or model .zip.")],
    out_file: Annotated[Path, typer.Option("--out", help="Trajectory file (.npz) to write.")],
    episodes: Annotated[int, typer.Option(min=1, max=10_000, help="Episodes to record.")] = 5,
    env: Annotated[str | None, typer.Option(help="Env id (default: the run's).")] = None,
    seed: Annotated[int, typer.Option(help="Seed of the first episode.")] = 10_000,
    algo: Annotated[str | None, typer.Option(help="Algorithm of a bare .zip.")] = None,
) -> None:
    """Record a policy's episodes (poses, actions, reward terms, contacts, energy, rays) to a file."""
    from boxpush2d.episodes import save_trajectory
    from boxpush2d.training.evaluate import evaluate, load_policy

    env_id, kwargs, policy = load_policy(model, env, algo)
    _, agg, trajectories = evaluate(env_id, kwargs, policy, episodes, seed, rays=True)
    save_trajectory(out_file, trajectories, meta={"model": str(model)})
    say(f"wrote {out_file}: {episodes} episodes, success rate {agg['success_rate']:.2f}")


LookOption = Annotated[
    str,
    typer.Option(
        help="debug: rays, HUD, trails; clean: the arena with its walls at its own aspect ratio, no rays, no HUD."
    ),
]
Fps = Annotated[
    float | None,
    typer.Option(help="Resample time to this frame rate (24, 30, 60) at real speed (default: one frame per decision)."),
]
Speed = Annotated[float, typer.Option(help="Playback speed (2: twice as fast as real time).")]
Trails = Annotated[
    bool | None, typer.Option("--trails/--no-trails", help="Paths behind agent and box (default: the look's).")
]
Names = Annotated[bool | None, typer.Option("--names/--no-names", help="Object names on the objects.")]
ScaleBar = Annotated[bool | None, typer.Option("--scale-bar/--no-scale-bar", help="A scale bar in metres.")]


def chosen_look(look: str, trails: bool | None = None, names: bool | None = None, scale_bar: bool | None = None):
    from boxpush2d.render.frames import get_look

    return get_look(look).but(trails=trails, names=names, scale_bar=scale_bar)


@app.command("video")
@user_errors
def video_cmd(
    inputs: Annotated[list[Path], typer.Argument(help="Trajectory files or run directories.")],
    out_file: Annotated[Path, typer.Option("--out", help="Output .mp4 (H.264) or .gif.")],
    episodes: Annotated[str | None, typer.Option(help="Episode indices, e.g. 0,2,3 (default: all).")] = None,
    fps: Fps = None,
    speed: Speed = 1.0,
    size: Annotated[
        str, typer.Option(help="Frame size WIDTHxHEIGHT of one episode (clean: the box it fits in).")
    ] = "512x512",
    look: LookOption = "debug",
    trails: Trails = None,
    names: Names = None,
    scale_bar: ScaleBar = None,
    grid: Annotated[bool, typer.Option(help="Episodes (or runs) side by side instead of one after another.")] = False,
    progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
) -> None:
    """Render recorded episodes to a video without a screen, at real speed."""
    import itertools

    from boxpush2d.episodes import load_trajectory
    from boxpush2d.export.run import parse_indices
    from boxpush2d.render.video import (
        check_grid_size,
        episode_frames,
        frame_times,
        grid_frames,
        parse_size,
        playback_rate,
        write_video,
    )

    wh = parse_size(size)
    style = chosen_look(look, trails, names, scale_bar)
    chosen = []
    for path in inputs:
        eps, _ = load_trajectory(path)
        index = parse_indices(episodes, len(eps), path)
        label = path.name if len(inputs) > 1 else None
        chosen += [
            (e, f"{label} #{i}" if label else f"episode {i}")
            for i, e in zip(index, [eps[i] for i in index], strict=True)
        ]
    if grid:
        check_grid_size(wh, len(chosen))
    rate = playback_rate(chosen[0][0], fps, speed)
    streams = [episode_frames(e, wh, title=t, look=style, fps=fps, speed=speed) for e, t in chosen]
    counts = [len(frame_times(e, fps, speed)) for e, _ in chosen]
    if grid:
        frames, total = grid_frames(streams), max(counts)
    else:
        frames, total = itertools.chain(*streams), sum(counts)
    info = write_video(frames, out_file, rate, total=total, progress=progress)
    note = " (padded by one pixel to even sides for H.264)" if info["padded"] else ""
    say(f"wrote {out_file}: {info['frames']} frames of {info['size'][0]}x{info['size'][1]} at {rate:g} fps{note}")


@app.command("ablate")
@user_errors
def ablate_cmd(
    study: Annotated[Path, typer.Argument(help="Study YAML file.")],
    out_dir: Annotated[Path | None, typer.Option("--out", help="Study directory (default studies/<name>).")] = None,
    backend: Annotated[str, typer.Option(help="local (process pool) or ray.")] = "local",
    workers: Annotated[int | None, typer.Option(help="Parallel runs (default: the cores).")] = None,
    address: Annotated[
        str | None, typer.Option(help="Ray cluster address: auto, or the head's host:port (default: RAY_ADDRESS).")
    ] = None,
    storage: Annotated[
        str, typer.Option(help="Ray: shared (every node mounts --out) or archive (runs come back packed).")
    ] = "shared",
    ray_resource: Annotated[
        str | None, typer.Option(help="Ray: a custom resource each run needs one unit of (places runs on nodes).")
    ] = None,
    archive_limit_mb: Annotated[float, typer.Option(help="Ray, archive storage: largest packed run folder.")] = 256.0,
    dry_run: Annotated[bool, typer.Option(help="List the runs and stop.")] = False,
    progress: Annotated[bool, typer.Option(help="Show progress.")] = True,
    wait: Annotated[bool, typer.Option(help="If another ablate holds the study directory, wait for it.")] = False,
) -> None:
    """Run a study: variants x seeds, resumable, results in SQLite; then `boxpush2d report`."""
    from boxpush2d.ablation.study import expand, load_study

    spec, base, _ = load_study(study)
    runs = expand(spec, base)
    if dry_run:
        table = Table("run id", "variant", "seed", "timesteps")
        for r in runs:
            table.add_row(r.id, Text(r.variant), str(r.seed), f"{r.config.total_timesteps:,}")
        out.print(table)
        say(f"{len(runs)} runs")
        return
    from boxpush2d.ablation.runner import run_study
    from boxpush2d.ablation.store import Store

    directory = run_study(study, out_dir, backend, workers, address, progress, wait=wait,
                          on_wait=lambda holder: say(f"waiting for {holder}, which holds the study directory"),
                          storage=storage, resource=ray_resource, archive_limit_mb=archive_limit_mb)  # fmt: skip
    with Store(directory / "results.sqlite") as store:
        counts = store.counts()
    say(f"{directory}: {counts['done']} done, {counts['failed']} failed of {sum(counts.values())} runs")  # fmt: skip
    if counts["failed"]:
        raise typer.Exit(1)


@app.command("report")
@user_errors
def report_cmd(study_dir: Annotated[Path, typer.Argument(help="A study directory made by `boxpush2d ablate`.")]):
    """Statistics, figures, videos and a viewer export of a study: report.md and summary.json."""
    from boxpush2d.ablation.report import report_main

    path = report_main(study_dir)
    say(f"wrote {path}")


@app.command("view")
@user_errors
def view_cmd(
    input_path: Annotated[Path, typer.Argument(metavar="INPUT", help="Trajectory file, run or study directory.")],
    host: Annotated[str, typer.Option(help="Address to bind (loopback unless told otherwise).")] = "127.0.0.1",
    port: Annotated[int, typer.Option(help="Port (the next free one if taken).")] = 8080,
    export: Annotated[Path | None, typer.Option(help="Write a self-contained HTML player instead.")] = None,
    player: Annotated[
        Path | None, typer.Option(help="Write a top-down HTML player with playback controls instead.")
    ] = None,
) -> None:
    """Browse recorded episodes in the browser (viser), or export them as one offline HTML file."""
    if player is not None:
        from boxpush2d.render.player import export_player

        out.print(f"wrote {export_player(input_path, player)}", highlight=False, soft_wrap=True)
        if export is None:
            return
    from boxpush2d.render.viewer import view_main

    view_main(input_path, host, port, export)


@app.command("animate")
@user_errors
def animate_cmd(
    scene: Annotated[str, typer.Argument(help="Catalog name (living_room, library), scene YAML or family name.")],
    push: Annotated[Path | None, typer.Option(help="Push policy (model.zip or run dir).")] = None,
    navigate: Annotated[Path | None, typer.Option(help="Navigation policy (model.zip or run dir).")] = None,
    style: Annotated[
        str | None,
        typer.Option(help="A named set of policies: generalist (the default), default, careful, hasty, scripted."),
    ] = None,
    waypoints: Annotated[
        str, typer.Option(help="on: plan intermediate goals at open places; off: push direct.")
    ] = "on",
    order: Annotated[str | None, typer.Option(help="Comma-separated box names, the order to deliver them.")] = None,
    out_dir: Annotated[Path, typer.Option("--out", help="Output directory.")] = Path("out/animate"),
    seed: Annotated[int, typer.Option(help="Seed of the episode (and of a generated scene).")] = 0,
    look: LookOption = "clean",
    fps: Fps = None,
    speed: Speed = 1.0,
    size: Annotated[str, typer.Option(help="Video frame size WIDTHxHEIGHT (clean: the box it fits in).")] = "640x640",
    trails: Trails = None,
    names: Names = None,
    scale_bar: ScaleBar = None,
    settle: Annotated[
        str, typer.Option(help="on: after its last leg, bring each box to rest on its pose; off: end there.")
    ] = "on",
    settle_tolerance: Annotated[
        str | None,
        typer.Option(
            help="POSITION[,ANGLE] [m, rad] the box settles within (default: the scene's animation_tolerance,"
            " else 0.05,0.05)."
        ),
    ] = None,
    rest: Annotated[
        str | None,
        typer.Option(help="Where the agent rests after settling: contact, step_back (default) or a point X,Y [m]."),
    ] = None,
) -> None:
    """Walk to each box and push it to its goal pose: trajectory, MP4, glTF, viewer HTML and a one-line summary."""
    from boxpush2d.animate import animate_main
    from boxpush2d.render.video import parse_size

    animate_main(
        scene,
        push=push,
        navigate=navigate,
        style=style,
        waypoints=waypoints,
        order=order,
        out=out_dir,
        seed=seed,
        look=chosen_look(look, trails, names, scale_bar),
        fps=fps,
        speed=speed,
        size=parse_size(size),
        echo=lambda line: out.print(line, highlight=False, soft_wrap=True, markup=False),
        settle=settle,
        settle_tolerance=settle_tolerance,
        rest=rest,
    )


@app.command("fit")
@user_errors
def fit_cmd(
    scene: Annotated[str, typer.Argument(help="The authored scene: a YAML file or a catalog name.")],
    budget: Annotated[
        int, typer.Option(min=1, help="Training timesteps, all roles together (spent in whole rollouts).")
    ] = 200_000,
    out_dir: Annotated[Path, typer.Option("--out", help="Writes OUT/push and OUT/navigate (and OUT/fit.json).")] = Path(
        "out/fit"
    ),
    push_from: Annotated[
        Path | None,
        typer.Option(
            help="Push policy folder to start from (default: the shipped generalist; scripted: the stand-in, untrained)."
        ),
    ] = None,
    navigate_from: Annotated[
        Path | None,
        typer.Option(
            help="Navigation policy folder to start from (default: the shipped generalist; scripted: untrained stand-in)."
        ),
    ] = None,
    episodes: Annotated[int, typer.Option(min=1, max=1000, help="Jittered animations per evaluation.")] = 10,
    eval_every: Annotated[int, typer.Option(min=1, help="Training timesteps between evaluations.")] = 20_000,
    target: Annotated[
        float, typer.Option(min=0.01, max=1.0, help="Success rate of the animation that ends the fit.")
    ] = 0.9,
    seed: Annotated[int, typer.Option(help="Seed of the first evaluation variant.")] = 0,
    progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
) -> None:
    """Fine-tune the generalist push and navigate policies on jittered variants of one authored scene
    (agent spawn and box start pose drawn round the authored ones, goal kept) until its animation succeeds
    in TARGET of the evaluated variants or the budget is spent; then `animate SCENE --push OUT/push
    --navigate OUT/navigate`."""
    from boxpush2d.animate.fit import FitConfig, describe, fit

    cfg = FitConfig(budget=budget, episodes=episodes, eval_every=eval_every, target=target, seed=seed)
    report = fit(scene, out_dir, cfg, push_from, navigate_from, progress=progress, echo=say)
    say(describe(report, out_dir))


@app.command("export")
@user_errors
def export_cmd(
    input_path: Annotated[Path, typer.Argument(metavar="INPUT", help="Trajectory file, run or animation directory.")],
    gltf: Annotated[Path | None, typer.Option(help="Write the episodes as a glTF 2.0 animation (.glb).")] = None,
    csv_dir: Annotated[
        Path | None, typer.Option("--csv", help="Write keyframes (t, x, y, theta) per body as CSV here.")
    ] = None,
    json_file: Annotated[
        Path | None, typer.Option("--json", help="Write every episode's keyframes to one JSON file.")
    ] = None,
    onnx_file: Annotated[
        Path | None, typer.Option("--onnx", help="Write the run's deterministic policy as ONNX.")
    ] = None,
    episodes: Annotated[str | None, typer.Option(help="Episode indices, e.g. 0,2,3 (default: all).")] = None,
    fps: Annotated[float | None, typer.Option(help="Keyframes per second (default: one per decision).")] = None,
    meshes: Annotated[str, typer.Option(help="boxes: the scene's shapes; simple: low-poly stand-ins.")] = "boxes",
    env: Annotated[str | None, typer.Option(help="Env id of a bare model file (--onnx).")] = None,
    algo: Annotated[str | None, typer.Option(help="Algorithm of a bare model file (--onnx).")] = None,
) -> None:
    """Episodes out to an animator's tools (glTF, CSV, JSON) and a trained policy out to an engine (ONNX)."""
    from boxpush2d.export.run import export_main

    export_main(input_path, gltf, csv_dir, json_file, onnx_file, episodes, fps, meshes, env, algo,
                echo=lambda line: out.print(line, highlight=False, soft_wrap=True, markup=False))  # fmt: skip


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
