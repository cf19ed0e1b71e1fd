"""The animation process: plan box paths with waypoints, then navigate and push, box by box.

`animate_main` is the `boxpush2d animate` command; :class:`Animator` runs a scene with any pair of
policies (trained, or the scripted stand-ins); :func:`plan_box` is the planner.
"""

from boxpush2d.animate.controller import AnimationResult, Animator, ControllerConfig, RolePolicy
from boxpush2d.animate.planner import BoxPlan, NoPathError, PlannerConfig, box_goals, direct_plan, plan_box
from boxpush2d.animate.run import animate_main, scripted_role, trained_role
from boxpush2d.animate.scripted import ScriptedNavigator, ScriptedPusher
from boxpush2d.animate.styles import STYLES, get_style

__all__ = [
    "STYLES",
    "AnimationResult",
    "Animator",
    "BoxPlan",
    "ControllerConfig",
    "NoPathError",
    "PlannerConfig",
    "RolePolicy",
    "ScriptedNavigator",
    "ScriptedPusher",
    "animate_main",
    "box_goals",
    "direct_plan",
    "get_style",
    "plan_box",
    "scripted_role",
    "trained_role",
]
