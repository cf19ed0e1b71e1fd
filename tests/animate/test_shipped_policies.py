"""The shipped generalist policies: they load, `animate` picks them by default, and they deliver the
box of an easy catalog episode with a fixed seed. Skipped until experiments/animation/train_generalist.sh
has produced policies/generalist_{push,navigate}/ (the scripted fallback is tested in test_cli.py)."""

import pytest

from boxpush2d.animate import Animator, get_style
from boxpush2d.animate.run import resolve_roles
from boxpush2d.animate.styles import GENERALIST, STYLES
from boxpush2d.scenes import catalog

needs_both = pytest.mark.skipif(
    bool(STYLES[GENERALIST].missing()), reason="the generalist policies are not trained yet (train_generalist.sh)"
)


@needs_both
def test_the_generalist_policies_load_and_animate_uses_them_by_default():
    notes: list[str] = []
    push, navigate = resolve_roles(None, None, None, notes.append)
    assert notes == [] and push.label == str(get_style(GENERALIST).push)
    assert push.env_id == "boxpush2d/Push-v0" and navigate.env_id == "boxpush2d/Navigate-v0"


@needs_both
def test_the_generalist_policies_deliver_the_living_room_ottoman():
    push, navigate = resolve_roles(None, None, GENERALIST)
    result = Animator(catalog("living_room"), push, navigate, seed=0).run()
    assert result.success, result.summary()


def test_the_shipped_generalist_navigation_policy_brings_the_scripted_pusher_to_the_ottoman():
    """The navigation half is shipped (policies/generalist_navigate); with the scripted pusher it delivers
    the living room's ottoman."""
    push, navigate = resolve_roles(None, None, "generalist-navigate")
    assert navigate.env_id == "boxpush2d/Navigate-v0" and navigate.label == str(STYLES["generalist-navigate"].navigate)
    result = Animator(catalog("living_room"), push, navigate, seed=0).run()
    assert result.success, result.summary()
