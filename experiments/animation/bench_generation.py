"""Time to generate and validate one scene (what each reset of an env on a family costs first), for
`furnished_room` side by side with `sparse` and `dense`, interleaved in one run so that the machine's
load falls on all alike. Writes results/generation.json; report.py quotes it in the README.

    python experiments/animation/bench_generation.py --scenes 40
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
FAMILIES = ("furnished_room", "sparse", "dense")


def main(argv: list[str] | None = None) -> None:
    from boxpush2d.scenes import generate

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenes", type=int, default=40, help="scenes per family")
    p.add_argument("--out", type=Path, default=HERE / "results" / "generation.json")
    a = p.parse_args(argv)
    times: dict[str, list[float]] = {f: [] for f in FAMILIES}
    for seed in range(a.scenes):
        for fam in FAMILIES:
            t = time.perf_counter()
            generate(fam, seed)
            times[fam].append(time.perf_counter() - t)
    median = {f: float(np.median(v)) * 1e3 for f, v in times.items()}
    result = {
        "command": "python " + " ".join([sys.argv[0], *(argv if argv is not None else sys.argv[1:])]),
        "machine": platform.platform(),
        "scenes": a.scenes,
        "median_ms": median,
        "ratio_to_sparse": {f: median[f] / median["sparse"] for f in FAMILIES},
    }
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(result, indent=2) + "\n")
    for f in FAMILIES:
        print(f"{f:16s} {median[f]:6.1f} ms per scene (median), x{result['ratio_to_sparse'][f]:.2f} of sparse")


if __name__ == "__main__":
    main()
