"""Write a copy of a curriculum file with its distances scaled (the half-size exploration world).

python experiments/exploration/scale_curriculum.py experiments/exploration/curriculum.yaml 0.5 \
    --out experiments/exploration/scaled/curriculum.yaml

Every lesson value of `scene_params.min_spawn_distance` and `scene_params.target_distance` is
multiplied by the factor; obstacle counts, thresholds and penalties are kept.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import yaml

DISTANCES = ("scene_params.min_spawn_distance", "scene_params.target_distance")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source", type=Path)
    ap.add_argument("factor", type=float)
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    doc = yaml.safe_load(args.source.read_text())
    for name in DISTANCES:
        for lesson in doc["environment_parameters"][name]["curriculum"]:
            lesson["value"] = round(lesson["value"] * args.factor, 3)
    header = (
        f"# {args.source.name} with its distances scaled by {args.factor:g}; written by\n"
        f"#   python {' '.join(sys.argv)}\n"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(header + yaml.safe_dump(doc, sort_keys=False, width=120))


if __name__ == "__main__":
    main()
