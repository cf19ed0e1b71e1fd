"""PPO on the batched core against the learner's ceiling, for two source trees side by side.

    PYTHONPATH=. python experiments/benchmarks/ppo_info_overhead.py \\
        --tree before=REVISION --tree after=. --rounds 3 --out FILE.json

For each tree (a checkout of boxpush2d, or a git revision of this repository, extracted with
`git archive` into a temporary folder; its package is imported in a child process with that tree
first on the path), each round and each N, the child measures, as `boxpush2d bench` does
(boxpush2d.bench.ppo_throughput: SB3 PPO, bench_core.py's reduced PPO settings, one torch thread,
timed from after learn's first reset):

- `env`: the SB3 adapter alone (make_batched_vec_env, Push-v0 with 12+12 rays, random actions),
  its infos read as SB3's collect_rollouts reads them and fed to the trainer's TermStats, no learner;
- `core`: PPO on `vec_env: batched` on the same env;
- `trainer`: the same with the callback the trainer attaches to every run for its per-term
  TensorBoard means and success rate (boxpush2d.training.train.TermStats) added to the bench's clock;
- `ceiling`: PPO on bench's FreeVecEnv with the same spaces, which does no work.

A short PPO run on two envs comes first in each child (the ray kernels loaded, torch warm) and is
not counted.

Each is given in env steps per wall second (bench's figure) and per CPU second of the measuring
process (`_cpu`: on a machine shared with other work, far steadier; torch runs one thread).
One process per tree stays up for the whole run; each measurement of one tree is followed by the same
measurement of the other (the order flipping each time), so that a machine loaded by other work
slows both alike. Each round gives the ratios core / ceiling and trainer / ceiling of one tree's
measurements in that round; the JSON holds every round, the medians of the rates and of the
ratios, and its command.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ENV_ID = "boxpush2d/Push-v0"
RAYS = 12

CHILD = """
import json, sys, time, types
import numpy as np
import boxpush2d
import boxpush2d.bench
import stable_baselines3
from stable_baselines3.common.callbacks import CallbackList
from boxpush2d.bench import BenchConfig, FreeVecEnv, env_kwargs, ppo_throughput
from boxpush2d.envs.vector import BatchedVectorEnv, make_batched_vec_env
from boxpush2d.training.train import TermStats

env_id, rays, timesteps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
cfg = BenchConfig(ppo_timesteps=timesteps, ppo={"n_steps": 64, "batch_size": 512, "n_epochs": 5,
                                                "learning_rate": 3e-4})
kw = env_kwargs(rays)
probe = BatchedVectorEnv(env_id, 1, **kw)
spaces = (probe.single_observation_space, probe.single_action_space)
probe.close()
learn = stable_baselines3.PPO.learn

def with_term_stats(self, total_timesteps, callback=None, **kwargs):  # the bench's clock, then TermStats
    return learn(self, total_timesteps, callback=CallbackList([callback, TermStats()]), **kwargs)

def core(n):
    return make_batched_vec_env(env_id, n, seed=cfg.seed, env_kwargs=kw)

marks = []  # (wall, CPU) at each of bench's clock readings: ppo_throughput's start and end

def clock():
    marks.append((time.perf_counter(), time.process_time()))
    return marks[-1][0]

boxpush2d.bench.time = types.SimpleNamespace(perf_counter=clock)

def rates(wall_rate):  # env steps per wall second (bench's figure) and per CPU second of this process
    (w0, c0), (w1, c1) = marks[-2:]
    return [wall_rate, wall_rate * (w1 - w0) / (c1 - c0)]

def env_alone(n, steps=2048):  # the adapter stepped as SB3 reads it, with TermStats: no learner
    venv = core(n)
    venv.reset()
    stats = TermStats()
    acts = np.random.default_rng(0).integers(0, venv.action_space.n, (max(20, steps // n), n))
    w0, c0 = time.perf_counter(), time.process_time()
    for a in acts:
        venv.step_async(a)
        _, _, dones, infos = venv.step_wait()
        for i, info in enumerate(infos):  # SB3's _update_info_buffer and its bootstrap test
            info.get("episode"), info.get("is_success")
            if dones[i] and info.get("terminal_observation") is not None:
                info.get("TimeLimit.truncated", False)
        stats.locals = {"infos": infos, "dones": dones}
        stats._on_step()
    w1, c1 = time.perf_counter(), time.process_time()
    venv.close()
    return [acts.size / (w1 - w0), acts.size / (c1 - c0)]

warm = BenchConfig(ppo_timesteps=128, ppo={"n_steps": 64, "batch_size": 64, "n_epochs": 1}, ppo_net=(16,))
ppo_throughput(lambda: core(2), warm)  # kernels loaded, torch warm
print("ready", flush=True)
for line in sys.stdin:  # "<what> <n>": one measurement, [per wall s, per CPU s] on one line
    what, n = line.split()
    n = int(n)
    if what == "env":
        out = env_alone(n)
    elif what == "ceiling":
        out = rates(ppo_throughput(lambda: FreeVecEnv(*spaces, n), cfg))
    else:
        stable_baselines3.PPO.learn = with_term_stats if what == "trainer" else learn
        try:
            out = rates(ppo_throughput(lambda: core(n), cfg))
        finally:
            stable_baselines3.PPO.learn = learn
    print(json.dumps(out), flush=True)
"""
MEASURES = ("env", "core", "trainer", "ceiling")


class Child:
    """One tree's measuring process, kept for the whole run (imports and warm-up paid once)."""

    def __init__(self, tree: Path, timesteps: int):
        env = {**os.environ, "PYTHONPATH": str(tree.resolve())}
        cmd = [sys.executable, "-c", CHILD, ENV_ID, str(RAYS), str(timesteps)]
        self.tree = tree
        self.proc = subprocess.Popen(cmd, env=env, cwd=tree, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self._expect("ready")

    def _expect(self, what: str) -> str:
        line = self.proc.stdout.readline().strip()
        if not line or (what and line != what):
            self.proc.kill()
            raise SystemExit(f"{self.tree}: the measuring process stopped (see its error above)")
        return line

    def measure(self, what: str, n: int) -> list[float]:
        self.proc.stdin.write(f"{what} {n}\n")
        self.proc.stdin.flush()
        return json.loads(self._expect(""))

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait(timeout=60)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tree", action="append", required=True, help="NAME=PATH of a boxpush2d checkout")
    ap.add_argument("--envs", type=int, nargs="+", default=[8, 64])
    ap.add_argument("--timesteps", type=int, default=4096)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    scratch = tempfile.TemporaryDirectory(prefix="ppo_info_overhead_")
    trees, revisions = {}, {}
    for item in args.tree:
        name, sep, where = item.partition("=")
        if sep and (Path(where) / "boxpush2d" / "__init__.py").is_file():
            trees[name] = Path(where)
            revisions[name] = _git("-C", where, "rev-parse", "HEAD") or "not a git checkout"
            continue
        commit = _git("rev-parse", "--verify", "--quiet", f"{where}^{{commit}}") if sep else None
        if commit is None:
            ap.error(
                f"--tree {item}: give NAME=PATH (a checkout holding boxpush2d/) or NAME=REVISION (of this repository)"
            )
        trees[name] = Path(scratch.name) / name
        trees[name].mkdir()
        archive = subprocess.run(["git", "archive", commit], capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(trees[name])], input=archive, check=True)
        revisions[name] = commit
    load = list(os.getloadavg())
    started = time.perf_counter()
    children = {name: Child(path, args.timesteps) for name, path in trees.items()}
    rounds: dict[str, list] = {name: [] for name in trees}
    try:
        flip = False
        for r in range(args.rounds):
            row = {name: {str(n): {} for n in args.envs} for name in trees}
            for n in args.envs:
                for what in MEASURES:  # each measure of every tree back to back, the order flipping
                    flip = not flip
                    for name in reversed(trees) if flip else trees:
                        print(f"round {r + 1}/{args.rounds}, N={n}, {what}: {name}", flush=True)
                        wall, cpu = children[name].measure(what, n)
                        row[name][str(n)].update({what: wall, f"{what}_cpu": cpu})
            for name in trees:
                for x in row[name].values():
                    for clock in ("", "_cpu"):
                        x[f"core_vs_ceiling{clock}"] = x[f"core{clock}"] / x[f"ceiling{clock}"]
                        x[f"trainer_vs_ceiling{clock}"] = x[f"trainer{clock}"] / x[f"ceiling{clock}"]
                rounds[name].append(row[name])
    finally:
        for child in children.values():
            child.close()
    result = {"command": "python " + " ".join([os.path.relpath(sys.argv[0]), *sys.argv[1:]]),
              "config": {"env_id": ENV_ID, "rays": f"{RAYS}+{RAYS}", "envs": args.envs, "timesteps": args.timesteps,
                         "rounds": args.rounds, "trees": revisions},
              "load_average_at_start": load, "rounds": rounds, "median": {}}  # fmt: skip
    keys = [f"{k}{clock}" for clock in ("", "_cpu") for k in (*MEASURES, "core_vs_ceiling", "trainer_vs_ceiling")]
    for name in trees:
        result["median"][name] = {
            str(n): {k: statistics.median(x[str(n)][k] for x in rounds[name]) for k in keys} for n in args.envs
        }
    result["wall_s"] = time.perf_counter() - started
    for clock in ("", "_cpu"):
        print("env steps per " + ("CPU second of the measuring process" if clock else "wall second"))
        print(f"{'tree':>10} {'N':>4} {'env':>8} {'core':>8} {'trainer':>8} {'ceiling':>8} {'core/ceil':>10} "
              f"{'trainer/ceil':>13}")  # fmt: skip
        for name, med in result["median"].items():
            for n, x in med.items():
                print(f"{name:>10} {n:>4} {x['env' + clock]:8.0f} {x['core' + clock]:8.0f} {x['trainer' + clock]:8.0f} "
                      f"{x['ceiling' + clock]:8.0f} {x['core_vs_ceiling' + clock]:10.3f} "
                      f"{x['trainer_vs_ceiling' + clock]:13.3f}")  # fmt: skip
    if args.out is not None:
        from boxpush2d.files import write_text_atomic

        write_text_atomic(args.out, json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.out}")
    scratch.cleanup()


def _git(*argv: str) -> str | None:
    done = subprocess.run(["git", *argv], capture_output=True, text=True, check=False)
    return done.stdout.strip() if done.returncode == 0 and done.stdout.strip() else None


if __name__ == "__main__":
    main()
