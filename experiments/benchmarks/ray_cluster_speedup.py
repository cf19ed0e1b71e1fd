"""The same study of 8 runs on the Ray backend on one node of 1 CPU, one node of 2 CPUs, and a head
(0 CPUs: it drives) plus two worker nodes of 1 CPU, each a fresh `ray.cluster_utils` cluster on this
machine (boxpush2d.ablation.cluster), as wall-clock ratios measured side by side in one run.

python experiments/benchmarks/ray_cluster_speedup.py --timesteps 4096 --out experiments/benchmarks/ray_cluster_speedup.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
from study_speedup import timed_study, write_study  # noqa: E402  (one implementation)

from boxpush2d.ablation.cluster import WORKER, local_cluster  # noqa: E402
from boxpush2d.ablation.store import Store  # noqa: E402

# name: (head CPUs, whether the head takes runs, the worker nodes' CPUs), as `ray start --num-cpus` would give them
SETUPS = {
    "1 node, 1 CPU": (1, True, ()),
    "1 node, 2 CPUs": (2, True, ()),
    "head + 2 workers of 1 CPU": (0, False, (1, 1)),
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--timesteps", type=int, default=16384)
    args = ap.parse_args()
    result = {"runs": args.seeds, "timesteps_per_run": args.timesteps, "cpus": os.cpu_count(),
              "load_average_at_start": os.getloadavg(), "setups": {}}  # fmt: skip
    with tempfile.TemporaryDirectory() as d:
        path = write_study(Path(d) / "study.yaml", args.seeds, args.timesteps)
        for i, (name, (head_cpus, head_runs, workers)) in enumerate(SETUPS.items()):
            t0 = time.perf_counter()
            with local_cluster(head_cpus, workers, head_runs=head_runs) as cluster:
                start = time.perf_counter() - t0  # the cluster's start, not counted in the study's time
                seconds, out = timed_study(path, Path(d) / f"s{i}", args.seeds, backend="ray",
                                           address=cluster.address, resource=WORKER)  # fmt: skip
            with Store(out / "results.sqlite") as store:
                nodes = len({r.node for r in store.runs()})
            result["setups"][name] = {"wall_s": round(seconds, 1), "cluster_start_s": round(start, 1),
                                      "nodes_that_ran": nodes}  # fmt: skip
            print(f"{name}: {seconds:.1f} s on {nodes} node(s) (cluster start {start:.1f} s)", flush=True)
    first = result["setups"][next(iter(SETUPS))]["wall_s"]
    for r in result["setups"].values():
        r["speedup_over_1_cpu"] = round(first / r["wall_s"], 2)
    result["load_average_at_end"] = os.getloadavg()
    result["command"] = " ".join(["python", "experiments/benchmarks/ray_cluster_speedup.py", *sys.argv[1:]])
    args.out.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
