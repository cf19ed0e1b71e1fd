"""Running a study: every pending run trained and evaluated by a local process pool or by Ray,
results kept in the SQLite store by the study's main process alone (so a kill loses nothing that
finished). Rerunning the same command resumes."""

from __future__ import annotations

import json
import math
import multiprocessing
import re
import shutil
import signal
import threading
import time
import traceback
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from boxpush2d.ablation.store import Store
from boxpush2d.ablation.study import Run, StudySpec, eval_env_kwargs, expand, load_study, run_id
from boxpush2d.errors import BoxPushError
from boxpush2d.files import DirectoryLock
from boxpush2d.training.config import RunConfig

CURVE_METRICS = ("success_rate", "return", "collisions", "path_optimality", "energy", "time_to_goal")


def execute(run_id: str, config: dict[str, Any], run_dir: str, evaluation: dict[str, Any]) -> dict[str, Any]:
    """Train and evaluate one run (in a worker). Never raises: errors come back as text."""
    started = time.perf_counter()
    try:
        return {"ok": True, **_execute(config, Path(run_dir), evaluation), "seconds": time.perf_counter() - started}
    except BaseException as err:  # noqa: BLE001 - a crashing run is recorded and the study goes on
        if isinstance(err, KeyboardInterrupt):
            raise
        return {
            "ok": False,
            "error": "".join(traceback.format_exception(err)),
            "seconds": time.perf_counter() - started,
        }


def _execute(config: dict[str, Any], run_dir: Path, evaluation: dict[str, Any]) -> dict[str, Any]:
    import torch

    from boxpush2d.files import RunDir
    from boxpush2d.multi import is_multi
    from boxpush2d.training.config import RunConfig
    from boxpush2d.training.evaluate import env_spaces, evaluate, model_policy
    from boxpush2d.training.models import load_model
    from boxpush2d.training.train import train

    cfg = RunConfig.model_validate(config)
    torch.set_num_threads(cfg.torch_threads)
    run = RunDir(run_dir)
    if run.config.exists() and run.latest_checkpoint() is None:
        shutil.rmtree(run_dir)  # interrupted before its first checkpoint: start again cleanly
    train(cfg, run_dir, resume=run.config.exists(), progress=False)
    spaces = env_spaces(cfg.env.id, cfg.env_kwargs())
    model = load_model(run.model, cfg.algo, spaces=spaces, hyperparameters=cfg.hyperparameters)
    metrics: dict[str, dict[str, float]] = {}
    own = cfg.env_kwargs()
    for scene in evaluation.get("scenes") or [""]:
        kwargs = eval_env_kwargs(own, scene)
        if is_multi(cfg.env.id):  # the shared policy acts for every agent
            from boxpush2d.multi.evaluate import evaluate_multi

            _, agg, _ = evaluate_multi(cfg.env.id, kwargs, model_policy(model), evaluation["episodes"],
                                    evaluation["seed"])  # fmt: skip
        else:
            _, agg, _ = evaluate(cfg.env.id, kwargs, model_policy(model), evaluation["episodes"], evaluation["seed"],
                                 evaluation.get("wall"))  # fmt: skip
        metrics[scene] = agg
    if "" in metrics:  # the run's own env holds where its curriculum ended
        metrics[""].update(lesson_metrics(json.loads(run.summary.read_text()).get("curriculum") or {}))
    curves = []
    import csv

    with run.eval_csv.open() as f:
        for row in csv.DictReader(f):
            for k in CURVE_METRICS:
                if k in row and row[k] not in ("", None):
                    curves.append((int(row["timesteps"]), k, float(row[k])))
    return {"metrics": metrics, "curves": curves}


def lesson_metrics(reached: dict[str, dict[str, int]]) -> dict[str, float]:
    """From a summary's curriculum block: the lesson reached by every parameter (1-based, the lowest
    of them) and whether each is in its last lesson; nothing for a run without lessons."""
    if not reached:
        return {}
    return {
        "lesson_reached": 1.0 + min(r["lesson"] for r in reached.values()),
        "last_lesson_reached": float(all(r["lesson"] == r["of"] - 1 for r in reached.values())),
    }


class Progress:
    """A bar of the runs finished, done / running / failed and an ETA from the mean time of finished
    runs; on Ray, per node (a node's id, shortened, as Ray's own tools show it) the runs training
    there now and those done and failed. `nodes` keeps, per node, done, failed and the most runs it
    trained at once (the driver stores it in the study's info as "nodes")."""

    WIDTH = 24  # characters of the bar

    def __init__(self, total: int, workers: int, show: bool):
        self.total, self.workers, self.show = total, workers, show
        self.durations: list[float] = []
        self.nodes: dict[str, dict[str, int]] = {}
        self.queued: int | None = None  # runs handed to Ray that have not started (None: not known)
        self.live = None

    def _node(self, node: str) -> dict[str, int]:
        return self.nodes.setdefault(node, {"running": 0, "done": 0, "failed": 0, "peak": 0})

    def __enter__(self):
        if self.show:
            from rich.live import Live

            self.live = Live(self.text({"done": 0, "running": 0, "failed": 0, "pending": self.total}), transient=False)
            self.live.start()
        return self

    def text(self, counts: dict[str, int]) -> str:
        running, pending = counts["running"], counts["pending"]
        if self.queued is not None:  # the store's running includes the runs queued on Ray
            running, pending = running - self.queued, pending + self.queued
        left = pending + running
        eta = "-"
        if self.durations and left:
            eta = f"{math.ceil(sum(self.durations) / len(self.durations) * left / self.workers)} s"
        finished = counts["done"] + counts["failed"]
        filled = round(self.WIDTH * finished / self.total) if self.total else self.WIDTH
        bar = "[" + "#" * filled + "-" * (self.WIDTH - filled) + f"] {finished}/{self.total}"
        lines = [f"{bar} runs: {counts['done']} done, {running} running, {counts['failed']} failed, "
                 f"{pending} pending; ETA {eta}"]  # fmt: skip
        lines += [f"  node {node[:8]}: {c['running']} running, {c['done']} done, {c['failed']} failed"
                  for node, c in self.nodes.items()]  # fmt: skip
        return "\n".join(lines)

    def update(self, counts: dict[str, int], seconds: float | None = None, node: str | None = None,
               status: str | None = None) -> None:  # fmt: skip
        if seconds is not None:
            self.durations.append(seconds)
        if node is not None and status is not None:
            self._node(node)[status] += 1
        if self.live is not None:
            self.live.update(self.text(counts))

    def training(self, counts: dict[str, int], where: dict[str, str], submitted: int) -> None:
        """`where`: the node of each submitted run that has started; `submitted`: runs handed to Ray."""
        for c in self.nodes.values():
            c["running"] = 0
        for node in where.values():
            c = self._node(node)
            c["running"] += 1
            c["peak"] = max(c["peak"], c["running"])
        self.queued = submitted - len(where)
        self.update(counts)

    def __exit__(self, *exc):
        if self.live is not None:
            self.live.stop()


def run_study(
    study_file: str | Path,
    out: str | Path | None = None,
    backend: str = "local",
    workers: int | None = None,
    address: str | None = None,
    progress: bool = True,
    retry_failed: bool = True,
    wait: bool = False,
    on_wait=None,
    storage: str = "shared",
    resource: str | None = None,
    archive_limit_mb: float = 256.0,
) -> Path:
    """Expand, register, run what is not done, and return the study directory. One process at a
    time owns a study directory (a second one exits 2 naming the holder, or waits with `wait`)."""
    from boxpush2d.ablation.artifacts import STORAGE_MODES

    if storage not in STORAGE_MODES:  # a user's mistake: named before anything is locked or started
        raise BoxPushError(f"--storage '{storage}'; allowed: {', '.join(STORAGE_MODES)}")
    if not archive_limit_mb > 0:
        raise BoxPushError(f"--archive-limit-mb {archive_limit_mb}; must be > 0")
    spec, base, _ = load_study(study_file)
    runs = expand(spec, base)
    out_dir = Path(out or Path("studies") / spec.name).resolve()
    lock = DirectoryLock(out_dir, "study directory").acquire(wait=wait, on_wait=on_wait)
    try:
        ray_options = {"storage": storage, "resource": resource, "archive_limit_mb": archive_limit_mb}
        _run_locked(spec, runs, out_dir, backend, workers, address, progress, retry_failed, ray_options)
    finally:
        lock.release()
    return out_dir


def _run_locked(spec: StudySpec, runs: list[Run], out_dir: Path, backend: str, workers: int | None,
                address: str | None, progress: bool, retry_failed: bool, ray_options: dict) -> None:  # fmt: skip
    workers = workers or max(1, multiprocessing.cpu_count())
    with Store(out_dir / "results.sqlite") as store:
        _register(store, spec, runs)
        store.recover()
        todo_status = ("pending", "failed") if retry_failed else ("pending",)
        todo = [r for r in runs if _status(store, r.id) in todo_status]
        evaluation = spec.eval.model_dump(mode="json")
        with Progress(len(runs), workers, progress) as bar:
            bar.update(store.counts())
            if backend == "local":
                _run_local(store, todo, out_dir, evaluation, workers, bar)
            elif backend == "ray":
                _run_ray(store, todo, out_dir, evaluation, workers, address, bar, **ray_options)
            else:
                raise BoxPushError(f"--backend '{backend}'; allowed: local, ray")


def _status(store: Store, run_id: str) -> str:
    row = store.db.execute("SELECT status FROM runs WHERE id = ?", (run_id,)).fetchone()
    return row[0]


def _register(store: Store, spec: StudySpec, runs: list[Run]) -> None:
    variants = list(dict.fromkeys(r.variant for r in runs))
    store.set_info("name", spec.name)
    store.set_info("baseline", spec.baseline)
    store.set_info("variants", variants)
    store.set_info("metrics", spec.metrics)
    store.set_info("eval_scenes", spec.eval.scenes or [""])
    store.set_info("spec", spec.model_dump(mode="json"))
    _adopt_older_rows(store, runs)
    store.add_runs((r.id, r.variant, r.seed, r.config.model_dump(mode="json")) for r in runs)


def _adopt_older_rows(store: Store, runs: list[Run]) -> None:
    """A store written before the run config gained a field holds its runs under ids of the older
    schema. Each row whose id is not one of this study's is re-read with today's RunConfig (the new
    field takes its default, which keeps the old behaviour); where that gives one of the study's runs
    for the same variant and seed, the row becomes it, so finished runs are not redone and never
    counted twice. Finished rows go first; a later row with no results for a run already held is dropped."""
    wanted = {r.id: r for r in runs}
    rows = sorted(store.runs(), key=lambda row: row.status != "done")
    held = {row.id for row in rows if row.id in wanted}
    for row in rows:
        if row.id in wanted:
            continue
        try:
            config = RunConfig.model_validate(row.config).model_dump(mode="json")
        except ValueError:  # pydantic's ValidationError among them
            continue  # not a run of today's schema: left as it is
        new = run_id(config)
        run = wanted.get(new)
        if run is None or (run.variant, run.seed) != (row.variant, row.seed):
            continue
        if new not in held:
            store.adopt(row.id, new, config)
            held.add(new)
        elif row.status != "done":
            store.drop(row.id)


def _record(store: Store, run: Run, result: dict[str, Any], bar: Progress) -> None:
    node = result.get("node")
    if result["ok"]:
        store.finish(run.id, result["seconds"], result["metrics"], result["curves"], node=node)
    else:
        store.fail(run.id, result["seconds"], result["error"], node=node)
    bar.update(store.counts(), result["seconds"], node=node, status="done" if result["ok"] else "failed")


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


@contextmanager
def _workers_stop_with_the_study() -> Iterator[None]:
    """SIGTERM to the study process ends it as Ctrl-C does, and whatever ends it early terminates the
    worker processes it started: they would otherwise train on as orphans (into folders a resumed
    study redoes). Their runs stay 'running' in the store, which a rerun puts back to pending."""
    before = set(multiprocessing.active_children())
    main = threading.current_thread() is threading.main_thread()  # only it may set signal handlers
    previous = signal.signal(signal.SIGTERM, _interrupt) if main else None
    try:
        yield
    except BaseException:
        for child in set(multiprocessing.active_children()) - before:
            child.terminate()
        raise
    finally:
        if main:
            signal.signal(signal.SIGTERM, previous)


def _run_local(store, todo: list[Run], out_dir: Path, evaluation, workers: int, bar: Progress) -> None:
    ctx = multiprocessing.get_context("spawn")  # a fresh interpreter per worker: no inherited torch state
    queue = list(todo)
    while queue:
        # the workers are stopped before the pool's exit, which would wait for their runs to finish
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool, _workers_stop_with_the_study():
            futures = {}
            broken = False
            while (queue or futures) and not broken:
                while queue and len(futures) < workers:
                    run = queue.pop(0)
                    run_dir = out_dir / "runs" / run.id
                    store.mark_running(run.id, str(run_dir))
                    futures[pool.submit(execute, run.id, run.config.model_dump(mode="json"), str(run_dir),
                                        evaluation)] = run  # fmt: skip
                bar.update(store.counts())
                done, _ = wait(futures, return_when=FIRST_COMPLETED)
                for fut in done:
                    run = futures.pop(fut)
                    try:
                        result = fut.result()
                    except BrokenProcessPool as err:
                        result = {"ok": False, "error": f"the worker process died: {err}", "seconds": 0.0}
                        broken = True
                    _record(store, run, result, bar)
            for fut, run in futures.items():  # a dead worker breaks the whole pool: these go again
                queue.insert(0, run)
                fut.cancel()


MAX_ATTEMPTS = 3  # a run lost this many times (dead node or worker) is recorded as failed


class Starts:
    """A Ray actor beside the driver: the node on which each run's current attempt started (each task
    tells it), for the progress per node; the store's 'running' also counts runs still queued."""

    def __init__(self):
        self.where: dict[str, tuple[str, str]] = {}

    def started(self, run_id: str, token: str, node: str) -> None:
        self.where[run_id] = (token, node)

    def snapshot(self) -> dict[str, tuple[str, str]]:
        return dict(self.where)


def execute_remote(run_id: str, config: dict[str, Any], run_dir: str, evaluation: dict[str, Any], token: str,
                   storage: str, archive_limit: int, starts=None) -> dict[str, Any]:  # fmt: skip
    """A Ray task: train in a staging folder of this attempt, then commit it under the fence
    (shared storage) or return it packed (archive). Never raises: errors come back as text.
    `starts` (a Starts actor) is told where the attempt runs."""
    import tempfile

    import ray

    from boxpush2d.ablation import artifacts

    node = ray.get_runtime_context().get_node_id()
    if starts is not None:
        starts.started.remote(run_id, token, node)  # fire and forget: progress only
    final = Path(run_dir)
    staging = artifacts.staging_dir(final, token) if storage == "shared" else Path(tempfile.mkdtemp()) / run_id
    started = time.perf_counter()
    try:
        result = execute(run_id, config, str(staging), evaluation)
        if result["ok"]:
            if storage == "shared":
                result["fenced"] = not artifacts.commit(staging, final, token)
            else:
                result["archive"] = artifacts.pack(staging, archive_limit, f"run {run_id}")
    except Exception as err:  # noqa: BLE001 - a failing commit or pack is the run's error, traceback whole
        result = {"ok": False, "error": "".join(traceback.format_exception(err)),
                  "seconds": time.perf_counter() - started}  # fmt: skip
    finally:
        if storage != "shared":
            shutil.rmtree(staging.parent, ignore_errors=True)
    return {**result, "node": node, "token": token}


def ray_failure(err) -> tuple[bool, str]:
    """(lost, text) of a Ray error from a run's task. A task that raised (`RayTaskError`: the code on
    the worker, e.g. boxpush2d not importable there) failed, and the text is the remote traceback
    whole; any other (node or worker died, object lost) lost the attempt, and the text is its reason
    in one line, for a retry elsewhere."""
    import ray

    if isinstance(err, ray.exceptions.RayTaskError):
        return False, re.sub(r"\x1b\[[0-9;]*m", "", str(err))  # without the terminal's colour codes
    first = str(err).strip().splitlines()[0] if str(err).strip() else ""
    return True, f"{type(err).__name__}: {first}"


def ray_init(address: str | None, workers: int) -> None:
    """--address (e.g. auto, or host:port) wins, then RAY_ADDRESS; with neither, a local Ray of
    `workers` CPUs (never a cluster that happens to be running on this machine)."""
    import os

    import ray

    address = address or os.environ.get("RAY_ADDRESS")
    if address:
        try:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        except ConnectionError as err:
            raise BoxPushError(f"--address {address}: no Ray cluster there ({err})") from None
    else:
        ray.init(address="local", num_cpus=workers, include_dashboard=False, log_to_driver=False)


def _run_ray(store, todo: list[Run], out_dir: Path, evaluation, workers: int, address: str | None, bar,
             storage: str = "shared", resource: str | None = None, archive_limit_mb: float = 256.0) -> None:  # fmt: skip
    try:
        import ray
    except ImportError:
        raise BoxPushError("the ray backend needs Ray: pip install 'boxpush2d[ray]'") from None
    from boxpush2d.ablation import artifacts

    started_here = not ray.is_initialized()
    if started_here:
        ray_init(address, workers)
    options: dict[str, Any] = {"num_cpus": 1, "max_retries": 0}  # retries are ours: counted and explained
    if resource:
        options["resources"] = {resource: 1}
    task = ray.remote(**options)(execute_remote)
    limit = int(archive_limit_mb * 2**20)
    pending, tokens = {}, {}
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    here = NodeAffinitySchedulingStrategy(ray.get_runtime_context().get_node_id(), soft=False)
    starts = ray.remote(num_cpus=0)(Starts).options(scheduling_strategy=here).remote()  # dies with the driver

    def submit(run: Run) -> None:
        run_dir = out_dir / "runs" / run.id  # absolute: a worker's cwd is not the study's
        token = tokens[run.id] = store.mark_running(run.id, str(run_dir))
        artifacts.set_fence(run_dir, token)
        ref = task.remote(run.id, run.config.model_dump(mode="json"), str(run_dir), evaluation, token, storage, limit,
                          starts)  # fmt: skip
        pending[ref] = run

    def training() -> None:
        try:
            seen = ray.get(starts.snapshot.remote(), timeout=30)
        except ray.exceptions.RayError:  # progress only: the study goes on without it
            return
        where = {r.id: seen[r.id][1] for r in pending.values() if seen.get(r.id, ("",))[0] == tokens[r.id]}
        bar.training(store.counts(), where, len(pending))

    try:
        for run in todo:
            submit(run)
        bar.update(store.counts())
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1, timeout=2.0)
            training()
            if not done:
                continue
            run = pending.pop(done[0])
            try:
                result = ray.get(done[0])
            except ray.exceptions.RayError as err:
                lost, reason = ray_failure(err)
                if not lost:  # the task itself raised: the run failed, its traceback whole
                    store.fail(run.id, 0.0, reason)
                    bar.update(store.counts(), None, node="?", status="failed")
                    continue
                attempts = store.lose(run.id, reason)
                if attempts < MAX_ATTEMPTS:
                    submit(run)
                    bar.update(store.counts())
                else:
                    store.fail(run.id, 0.0, f"lost {attempts} times; last: {reason}")
                    bar.update(store.counts(), None, node="?", status="failed")
                continue
            if result.get("ok") and "archive" in result:
                try:
                    if result["token"] != store.token(run.id):
                        raise BoxPushError(f"run {run.id}: a stale attempt's archive")
                    artifacts.unpack(result.pop("archive"), Path(out_dir / "runs" / run.id), result["token"])
                except Exception as err:  # noqa: BLE001 - recorded as the run's error
                    result = {**result, "ok": False, "error": "".join(traceback.format_exception(err))}
            if result.get("fenced"):
                result = {**result, "ok": False, "error": "the attempt was fenced off: a newer one holds the run"}
            _record(store, run, result, bar)
        bar.training(store.counts(), {}, 0)  # nothing trains any more
        store.set_info("nodes", bar.nodes)  # done, failed and the most runs at once, per node
    finally:
        if not pending:
            artifacts.clear_staging(out_dir / "runs")
        if started_here:
            ray.shutdown()
