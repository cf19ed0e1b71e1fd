"""One delivery run, phase by phase: its plans (start, waypoints, corridor angles) and, per phase, the
role, leg, outcome and where the box and the agent were. The same variant of the scene per seed as
measure_delivery.py. For tracing why a box was not delivered:

    python experiments/animation/probes/trace_delivery.py library 5 --replan 0 0.6 \\
        --out experiments/animation/probes/library_wall_jam.txt
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from measure_waypoints import roles, variant  # noqa: E402  (one implementation)


def trace(scene: str, seed: int, policies: str, replan: float) -> list[str]:
    from boxpush2d.animate import Animator, ControllerConfig

    spec = variant(scene, seed)
    push, navigate = roles(policies)
    result = Animator(spec, push, navigate, ControllerConfig(replan_distance=replan), seed=seed).run()
    ep = result.episode
    agent = ep.bodies.index(spec.agent().name)
    lines = [f"## {scene} seed {seed}, {policies}, replan_distance {replan}", result.summary()]
    for p in result.plans:
        wps = ", ".join(f"({x:.2f}, {y:.2f})" for x, y in p.waypoints)
        lines.append(f"plan for {p.box} from ({p.path[0][0]:.2f}, {p.path[0][1]:.2f}): waypoints {wps or '-'}")
    for ph in result.phases:
        end = min(ph["end_step"], len(ep.pose) - 1)
        b0, b1 = ep.pose[ph["start_step"], ep.bodies.index(ph["box"])], ep.pose[end, ep.bodies.index(ph["box"])]
        a = ep.pose[end, agent]
        lines.append(
            f"{ph['role']:9s} leg {ph['leg']:2d} t {ph['start_time']:6.1f}-{ph['end_time']:6.1f} {ph['outcome']:10s}"
            f" box {np.round(b0, 2).tolist()} -> {np.round(b1, 2).tolist()} agent {np.round(a[:2], 2).tolist()}"
        )
    return lines


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scene", help="a catalog name or a scene file")
    p.add_argument("seeds", type=int, nargs="+")
    p.add_argument("--policies", default="generalist")
    p.add_argument("--replan", type=float, nargs="+", default=[0.6])
    p.add_argument("--out", type=Path)
    a = p.parse_args(argv)
    command = "python " + " ".join([sys.argv[0], *(argv if argv is not None else sys.argv[1:])])
    lines = [f"Made by `{command}`", ""]
    for seed in a.seeds:
        for replan in a.replan:
            lines += [*trace(a.scene, seed, a.policies, replan), ""]
    text = "\n".join(lines)
    print(text)
    if a.out:
        a.out.write_text(text)


if __name__ == "__main__":
    main()
