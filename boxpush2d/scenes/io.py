"""Reading and writing scene files, the catalog, and resolving a scene by name or path."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from boxpush2d.config import parse_model, read_yaml, unknown_name_message
from boxpush2d.errors import ConfigError
from boxpush2d.files import write_text_atomic
from boxpush2d.scenes.generators import FAMILIES, generate
from boxpush2d.scenes.spec import SceneSpec
from boxpush2d.scenes.validation import validate_scene

CATALOG_DIR = Path(__file__).parent / "catalog"


def parse_scene(raw: Any, source: str | None = None) -> SceneSpec:
    """Schema plus semantic validation of a scene given as plain data."""
    if not isinstance(raw, dict):
        raise ConfigError([f"a scene file must be a mapping of keys, got {type(raw).__name__}"], source)
    spec = parse_model(SceneSpec, raw, source)
    return validate_scene(spec, source)


def load(path: str | os.PathLike) -> SceneSpec:
    return parse_scene(read_yaml(path), str(path))


def save(spec: SceneSpec, path: str | os.PathLike) -> Path:
    """Write atomically: a reader never sees half a scene file."""
    return write_text_atomic(Path(path), spec.to_yaml())


def catalog_names() -> list[str]:
    return sorted(p.stem for p in CATALOG_DIR.glob("*.yaml"))


def catalog(name: str) -> SceneSpec:
    path = CATALOG_DIR / f"{name}.yaml"
    if not path.exists():
        raise ConfigError([unknown_name_message("catalog scene", name, catalog_names())])
    return load(path)


def resolve(
    scene: str | os.PathLike | SceneSpec,
    rng: np.random.Generator | int | None = None,
    params: dict[str, Any] | None = None,
) -> SceneSpec:
    """A scene from a family name (generated from `rng`), a catalog name, or a YAML path."""
    if isinstance(scene, SceneSpec):
        return scene
    text = str(scene)
    if text in FAMILIES:
        return generate(text, rng, params)
    if params:
        raise ConfigError([f"scene_params apply to generated families only, not to '{text}'"])
    if text.endswith((".yaml", ".yml")) or os.sep in text:
        return load(text)
    if text in catalog_names():
        return catalog(text)
    known = sorted(set(FAMILIES) | set(catalog_names()))
    raise ConfigError([unknown_name_message("scene", text, known) + " (or a path to a .yaml file)"])
