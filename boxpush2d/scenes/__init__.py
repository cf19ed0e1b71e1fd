"""Scenes as data: the schema, validation, generators and the catalog."""

from boxpush2d.scenes.generators import FAMILIES, family, generate
from boxpush2d.scenes.io import catalog, catalog_names, load, parse_scene, resolve, save
from boxpush2d.scenes.spec import SceneSpec
from boxpush2d.scenes.validation import check_scene, validate_scene

__all__ = [
    "FAMILIES",
    "SceneSpec",
    "catalog",
    "catalog_names",
    "check_scene",
    "family",
    "generate",
    "load",
    "parse_scene",
    "resolve",
    "save",
    "validate_scene",
]
