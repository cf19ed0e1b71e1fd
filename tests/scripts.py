"""Loading a committed script under experiments/ as a module, for tests of its functions."""

import importlib.util
from pathlib import Path
from types import ModuleType

EXPERIMENTS = Path(__file__).parents[1] / "experiments"


def load_script(relative: str, name: str) -> ModuleType:
    """The module of experiments/`relative`, imported as `name` (it has no package of its own)."""
    spec = importlib.util.spec_from_file_location(name, EXPERIMENTS / relative)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
