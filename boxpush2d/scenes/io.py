"""Reading and writing scene files, the catalog, and resolving a scene by name or path."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from boxpush2d.config import parse_model, unknown_name_message
from boxpush2d.errors import ConfigError
from boxpush2d.scenes.generators import FAMILIES, generate
from boxpush2d.scenes.spec import SceneSpec
from boxpush2d.scenes.validation import validate_scene

CATALOG_DIR = Path(__file__).parent / "catalog"


class DuplicateKeyError(yaml.YAMLError):
    pass


class _UniqueKeyLoader(yaml.SafeLoader):
    """safe_load that refuses a key given twice in one mapping (YAML would keep the last)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                mark = key_node.start_mark
                raise DuplicateKeyError(f"line {mark.line + 1}, column {mark.column + 1}: key '{key}' is given twice")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def read_yaml(path: str | os.PathLike) -> Any:
    """Parse a YAML file with safe_load; a missing file or a syntax error names the file and line."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(["file not found"], str(p)) from None
    except (OSError, UnicodeDecodeError) as err:
        raise ConfigError([f"cannot read: {err}"], str(p)) from None
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader subclass)
    except DuplicateKeyError as err:
        raise ConfigError([str(err)], str(p)) from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        problem = getattr(err, "problem", None) or str(err)
        raise ConfigError([f"{where}invalid YAML ({problem})"], str(p)) from None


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


def write_text_atomic(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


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
