"""No module of boxpush2d reads a private name of another: what one module needs of another is public.

Private here is one leading underscore. A module may use its own private names on any object (a
class's helper reading another instance of that class); third-party private attributes that a
protocol makes us touch are listed with their reason.
"""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "boxpush2d"
THIRD_PARTY = {
    "_last_obs": "SB3 BaseAlgorithm: the curriculum callback restarts rollouts after a reset",
    "_last_episode_starts": "SB3 BaseAlgorithm, as above",
    "_last_original_obs": "SB3 BaseAlgorithm, as above (VecNormalize)",
    "_reset_seeds": "SB3 VecEnv: restoring the envs' RNGs clears its pending seeds",
    "_space": "pymunk Space: the compiled physics steps call Chipmunk on the Space's own C object",
    "_constraint": "pymunk Constraint: the compiled steps set a box's floor-joint force limits in C",
}


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _own_names(tree: ast.AST) -> set[str]:
    """Private names a module defines: functions, classes, assignments, attributes it sets, fields."""
    own = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            own.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            own.add(node.id)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            own.add(node.attr)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            own.add(node.target.id)
    return {n for n in own if _private(n)}


def private_reads(package: Path) -> list[str]:
    """Each place in `package` that imports or reads a private name of another module."""
    found = []
    for path in sorted(package.rglob("*.py")):
        rel = path.relative_to(package).as_posix()
        tree = ast.parse(path.read_text())
        own = _own_names(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("boxpush2d"):
                found += [f"{rel}:{node.lineno}: imports {a.name}" for a in node.names if _private(a.name)]
            elif isinstance(node, ast.Attribute) and _private(node.attr):
                mine = isinstance(node.value, ast.Name) and node.value.id in ("self", "cls")
                if not mine and node.attr not in own and node.attr not in THIRD_PARTY:
                    found.append(f"{rel}:{node.lineno}: reads {ast.unparse(node)}")
    return found


def test_no_module_reads_a_private_name_of_another():
    assert private_reads(PACKAGE) == []


def test_the_check_sees_a_private_read_and_a_private_import(tmp_path):
    (tmp_path / "a.py").write_text("def f(sensor, env):\n    return sensor._offsets, env._low\n")
    (tmp_path / "b.py").write_text("from boxpush2d.a import _helper\n")
    (tmp_path / "c.py").write_text("class C:\n    def __init__(self):\n        self._x = 1\n\n"
                                   "    def same(self, other):\n        return other._x\n")  # fmt: skip
    assert private_reads(tmp_path) == ["a.py:2: reads sensor._offsets", "a.py:2: reads env._low",
                                       "b.py:1: imports _helper"]  # fmt: skip
