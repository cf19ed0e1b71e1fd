import pytest

from boxpush2d.scenes.spec import SceneSpec


def make_spec(**kw) -> SceneSpec:
    """A scene from keyword overrides of a bare 40 x 10 m arena with one agent in a corner."""
    data = {
        "name": "probe",
        "arena": {"width": 40.0, "height": 10.0},
        "agents": [{"position": (1.0, 9.0)}],
    }
    data.update(kw)
    return SceneSpec.model_validate(data)


@pytest.fixture
def spec_factory():
    return make_spec
