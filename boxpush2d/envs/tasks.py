"""The registered tasks of the three studies. Each class documents its id's defaults."""

from __future__ import annotations

from typing import Any, ClassVar

from boxpush2d.envs.base import BoxPushEnv

_PUSH_SENSORS = {
    "agent": {"n_rays": 12, "ray_length": 10.0, "detectable_tags": ["obstacle", "wall", "box"]},
    "box": {"n_rays": 12, "ray_length": 5.0, "detectable_tags": ["obstacle", "wall"]},
}
_PUSH_OBS = [
    "goal_in_box",
    "orientation",
    "box_in_agent",
    "agent_velocity",
    "agent_rays",
    "box_rays",
]


class PushEnv(BoxPushEnv):
    """Push the box to its goal pose.

    Description:
        The box study's task: an agent pushes a box to a goal position (within epsilon_p) and
        orientation (within epsilon_phi) among static obstacles. Default scene `sparse`: box and goal
        positions fixed, their orientations drawn at every reset; `dense` puts three layers of
        obstacles between them.
    Observation:
        Box of float32: s_p (goal relative to the box, box frame, / arena diagonal), s_h (sin, cos of
        the orientation error), s_i (box relative to the agent in the agent frame, and its relative
        heading), the agent's velocity in its frame / its limits, 12 agent rays and 12 box rays in the
        ML-Agents encoding; `box_size` can be added (conditions DB, DC). The paper's inputs are the
        same kinds (section 4.1); the ray counts and normalisations are boxpush2d's choice.
    Action:
        `discrete6` by default; also `discrete7`, `continuous`, `multidiscrete`, `diffdrive`.
    Reward:
        Preset `box_manipulation`: forward progress, orientation progress, collision and finish time
        (the paper's appendix) plus a success bonus; every weighted term in info["reward/<name>"].
        The weights and the success bonus are boxpush2d's choice: the paper gives no weights and
        names no success reward.
    Termination:
        Terminated when the goal pose is reached; truncated after `max_steps` decisions.
    Registered ids:
        boxpush2d/Push-v0 (scene sparse), boxpush2d/PushDense-v0 (scene dense).
    """

    ENV_ID = "boxpush2d/Push-v0"
    DEFAULTS: ClassVar[dict[str, Any]] = {
        "scene": "sparse",
        "sensors": _PUSH_SENSORS,
        "observation": _PUSH_OBS,
        "max_steps": 600,
    }


class PushDenseEnv(PushEnv):
    __doc__ = PushEnv.__doc__
    ENV_ID = "boxpush2d/PushDense-v0"
    DEFAULTS: ClassVar[dict[str, Any]] = {**PushEnv.DEFAULTS, "scene": "dense", "max_steps": 900}


class NavigateEnv(BoxPushEnv):
    """Move the agent to a position: by default the pushing side of the box.

    Description:
        The navigation policy of the box study's animation process (section 3): here, reach the point
        behind the box, opposite its goal, so that a push policy can take over (boxpush2d's choice).
    Observation:
        The goal relative to the agent (agent frame, / arena diagonal), the box relative to the agent
        and its relative heading, the agent's velocity / its limits, 12 agent rays.
    Action:
        `discrete6` by default (every action mode works).
    Reward:
        Preset `navigation`: forward progress of the agent, collision, finish time, success.
    Termination:
        Terminated within 0.5 m of the goal point; truncated after `max_steps`.
    Registered ids:
        boxpush2d/Navigate-v0 (scene sparse, goal behind_box).
    """

    ENV_ID = "boxpush2d/Navigate-v0"
    DEFAULT_PRESET = "navigation"
    DEFAULTS: ClassVar[dict[str, Any]] = {
        "scene": "sparse",
        "goal": "behind_box",
        "sensors": {"agent": _PUSH_SENSORS["agent"]},
        "observation": ["goal_in_agent", "box_in_agent", "agent_velocity", "agent_rays"],
        "max_steps": 400,
    }


class ExploreEnv(BoxPushEnv):
    """Find and touch the target in an arena of random obstacles.

    Description:
        The exploration study (section 3.4): a 50 x 50 arena, random 3 x 3 obstacles, the target at a
        set distance (the paper's units read as metres). Also the structured transfer scenes rooms,
        corridor, corridor_tight, turn, crossroad (section 6.5; their sizes are boxpush2d's choice).
    Observation:
        14 agent rays over +-120 degrees, length 20 m, tags obstacle/wall/target (ML-Agents
        encoding; the paper's section 3.2), and the agent's velocity in its frame / its limits (not in
        the paper's observation: boxpush2d's choice).
    Action:
        `multidiscrete` by default: forward/back, side, rotation, each in {-1, 0, 1}.
    Reward:
        Preset `exploration`: 5 x target - (0.1 x collisions + 0.001 x steps) (section 5.2);
        `exploration_hard` is the harder penalty p = p_offset + c_o (section 6.3). With reward_floor -5
        (boxpush2d's choice; the paper gives no value) an episode ends at the 5th collision with offset
        0.5 and at the 3rd with offset 2.5, as Figure 4 says.
    Termination:
        Terminated when the agent touches the target (or the return drops below `reward_floor`);
        truncated after `max_steps`.
    Registered ids:
        boxpush2d/Explore-v0 (scene explore).
    """

    ENV_ID = "boxpush2d/Explore-v0"
    DEFAULT_PRESET = "exploration"
    DEFAULTS: ClassVar[dict[str, Any]] = {
        "scene": "explore",
        "action_mode": "multidiscrete",
        "sensors": {
            "agent": {
                "fan_rays": 14,
                "max_ray_degrees": 120.0,
                "ray_length": 20.0,
                "detectable_tags": ["obstacle", "wall", "target"],
            }  # fmt: skip
        },
        "observation": ["agent_velocity", "agent_rays"],
        "max_steps": 1000,
    }


class ExploreCameraEnv(ExploreEnv):
    """Find and touch the target, seen through an egocentric camera instead of rays.

    Description:
        The exploration study's camera variant (section 6.4): the task of boxpush2d/Explore-v0 with the
        LIDAR fan replaced by a camera of 84 x 84 RGB images. The camera's placement is not given by
        the study: here it is egocentric and top-down, turns with the agent (its heading up) and sees
        20 m x 20 m around it, as far as the rays reach (boxpush2d's choice).
    Observation:
        Dict: `image` (uint8, 3 x 84 x 84, channels first, the frame renderer's palette) and `vector`
        (the agent's velocity in its frame / its limits).
    Action:
        `multidiscrete` by default, as Explore-v0.
    Reward:
        Preset `exploration`, as Explore-v0.
    Termination:
        As Explore-v0.
    Registered ids:
        boxpush2d/ExploreCamera-v0 (scene explore).
    """

    ENV_ID = "boxpush2d/ExploreCamera-v0"
    DEFAULTS: ClassVar[dict[str, Any]] = {
        **ExploreEnv.DEFAULTS,
        "sensors": {"agent": None, "camera": {"size": [84, 84], "fov": 20.0, "rotate": True, "channels": "rgb"}},
        "observation": ["agent_velocity"],
    }


class FrictionBandsEnv(BoxPushEnv):
    """Push the box into the target region on the other friction band.

    Description:
        The physics-aware study's variable-friction task: a floor of two bands (mu 0.2 and 0.8);
        the box starts on one and the target region lies on the other, so the short path and the
        low-friction path differ. info["zone"] names the band under the box at every step.
    Observation:
        The region's centre relative to the box (box frame), the box relative to the agent, the box
        position in the arena (which band it is on), the agent's velocity, 12 agent rays (boxpush2d's
        choice: the study observes the robot's and the box's poses).
    Action:
        `diffdrive` by default: the slides' four wheel commands of the Fetch base (forward, turn
        left, turn right, stop).
    Reward:
        Preset `friction_basic`: 10 success, -10 per wall collision, -0.5 per pushing step, -1 per
        other step; `friction_energy` replaces the pushing cost by -0.5 c(t), the adaptive energy cost.
    Termination:
        Terminated when the box's centre is inside the region; truncated after `max_steps`.
    Registered ids:
        boxpush2d/FrictionBands-v0 (scene friction_bands).
    """

    ENV_ID = "boxpush2d/FrictionBands-v0"
    DEFAULT_PRESET = "friction_basic"
    DEFAULTS: ClassVar[dict[str, Any]] = {
        "scene": "friction_bands",
        "action_mode": "diffdrive",
        "sensors": {"agent": _PUSH_SENSORS["agent"]},
        "observation": [
            "goal_in_box",
            "box_in_agent",
            "box_position",
            "agent_velocity",
            "agent_rays",
        ],
        "max_steps": 400,
    }


class VariableMassEnv(BoxPushEnv):
    """Push one of two boxes (10 kg and 50 kg) out of the circle.

    Description:
        The physics-aware study's variable-mass task: the agent starts at the circle's centre facing
        one of four directions, a light and a heavy box of the same shape either side of it
        (`scene_params.configuration` picks which side for each facing, 16 configurations).
        info["box_outside"] names the box that left the circle.
    Observation:
        Both boxes relative to the agent (agent frame), the circle's centre relative to the agent,
        the agent's velocity, 12 agent rays.
    Action:
        `diffdrive` by default.
    Reward:
        Preset `mass_basic`: 100 success, -10 per collision; `mass_energy` pays a success reward that
        falls with the episode's relative energy, 100 (1 - c(tau)/2), c(tau) the episode energy
        normalised by the running min and max over successful episodes (so it never pays for spending
        energy, the reading chosen for the study's "100 c(tau)").
    Termination:
        Terminated when a box's centre leaves the circle; truncated after `max_steps`.
    Registered ids:
        boxpush2d/VariableMass-v0 (scene variable_mass).
    """

    ENV_ID = "boxpush2d/VariableMass-v0"
    DEFAULT_PRESET = "mass_basic"
    DEFAULTS: ClassVar[dict[str, Any]] = {
        "scene": "variable_mass",
        "action_mode": "diffdrive",
        "sensors": {"agent": _PUSH_SENSORS["agent"]},
        "observation": ["boxes_in_agent", "goal_in_agent", "agent_velocity", "agent_rays"],
        "max_steps": 400,
    }


TASKS = (PushEnv, PushDenseEnv, NavigateEnv, ExploreEnv, ExploreCameraEnv, FrictionBandsEnv, VariableMassEnv)
