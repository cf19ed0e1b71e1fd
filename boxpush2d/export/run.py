"""`boxpush2d export INPUT`: recorded episodes to glTF / CSV / JSON keyframes, a run's policy to ONNX."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from boxpush2d.errors import BoxPushError


def parse_indices(text: str | None, count: int, source: Path) -> list[int]:
    """`--episodes 0,2,3` (default: all) checked against the `count` episodes of `source`."""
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


def export_main(
    input_path: Path,
    gltf: Path | None = None,
    csv_dir: Path | None = None,
    json_file: Path | None = None,
    onnx_file: Path | None = None,
    episodes: str | None = None,
    fps: float | None = None,
    meshes: str = "boxes",
    env: str | None = None,
    algo: str | None = None,
    echo: Callable[[str], Any] = print,
) -> dict[str, Any]:
    """Every output asked for; a BoxPushError (exit 2) for bad input before anything is written."""
    from boxpush2d.export.gltf import MESH_STYLES
    from boxpush2d.export.keyframes import check_fps

    if gltf is None and csv_dir is None and json_file is None and onnx_file is None:
        raise BoxPushError("nothing to export: give --gltf FILE, --csv DIR, --json FILE or --onnx FILE")
    if meshes not in MESH_STYLES:
        raise BoxPushError(f"--meshes '{meshes}': expected one of {', '.join(MESH_STYLES)}")
    check_fps(fps)
    if gltf is not None and Path(gltf).suffix.lower() != ".glb":
        raise BoxPushError(f"--gltf {gltf}: the export is binary glTF; name the file .glb")
    written: dict[str, Any] = {}
    chosen = None
    if gltf is not None or csv_dir is not None or json_file is not None:
        from boxpush2d.episodes import load_trajectory

        eps, _ = load_trajectory(input_path)
        if not eps:
            raise BoxPushError(f"{input_path}: the trajectory file holds no episodes")
        chosen = {i: eps[i] for i in parse_indices(episodes, len(eps), Path(input_path))}
    if onnx_file is not None:  # the model loads before any file is written: a bad run leaves nothing
        from boxpush2d.export.policy import export_onnx, load_model

        env_id, env_kwargs, model = load_model(Path(input_path), env, algo)
        written["onnx"] = export_onnx(model, env_id, env_kwargs, Path(onnx_file), source=str(input_path))
    if gltf is not None:
        from boxpush2d.export.gltf import export_gltf

        written["gltf"] = export_gltf(chosen, gltf, fps=fps, meshes=meshes, source=str(input_path))
    if csv_dir is not None:
        from boxpush2d.export.keyframes import write_csv

        written["csv"] = write_csv(chosen, csv_dir, fps)
    if json_file is not None:
        from boxpush2d.export.keyframes import write_json

        written["json"] = write_json(chosen, json_file, fps)
    for kind, what in written.items():
        n = f"{len(what)} files in {csv_dir}" if kind == "csv" else str(what)
        echo(f"wrote {kind}: {n}")
    return written
