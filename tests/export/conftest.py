"""The animation the export tests read: the scripted agent pushes the crate to its goal (the crate moves)."""

from __future__ import annotations

import pytest

import boxpush2d  # noqa: F401 - registers the envs
from boxpush2d.animate import animate_main
from tests.animate.conftest import open_scene


@pytest.fixture(scope="session")
def animation(tmp_path_factory):
    """An animate OUT directory: one episode in which the scripted agent pushes the crate to its goal."""
    out = tmp_path_factory.mktemp("animate")
    animate_main(open_scene(angle=None), style="scripted", out=out, video=False, html=False, echo=lambda _: None)
    return out
