"""Action modes, chosen by name: each turns a policy's action into a command for the agent's drive.

Every mode holds its own small state (reset per episode) and commands the force-limited servo of
`World.drive`; none sets a velocity directly.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from gymnasium import spaces

from boxpush2d.config import unknown_name_message
from boxpush2d.errors import ConfigError


class ActionMode:
    name: str = ""
    space: spaces.Space

    def __init__(self, max_speed: float, max_angular_speed: float, radius: float):
        self.max_speed = max_speed  # [m/s]
        self.max_angular_speed = max_angular_speed  # [rad/s]
        self.radius = radius  # [m]

    def reset(self) -> None:
        """Forget state from the previous episode."""

    def command(self, action, dt: float) -> tuple[float, float, float]:
        """(forward [m/s], left [m/s], turn rate [rad/s]) in the agent frame, for one decision."""
        raise NotImplementedError

    def normalised(self, action) -> np.ndarray:
        """The action in [-1, 1] per component, for costs such as `action`."""
        raise NotImplementedError


class Continuous(ActionMode):
    """(k_phi, k_v) in [-1, 1]^2: turn rate k_phi·omega_max and forward acceleration k_v·a_max,
    integrated over the decision as in the box study's Eq. 2 (v <- v + k_v dt)."""

    name = "continuous"
    ACCEL_TIME = 0.5  # [s] from standstill to top speed at k_v = 1

    def __init__(self, *args):
        super().__init__(*args)
        self.space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.speed = 0.0

    def reset(self) -> None:
        self.speed = 0.0

    def command(self, action, dt):
        k_phi, k_v = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        accel = self.max_speed / self.ACCEL_TIME
        self.speed = float(np.clip(self.speed + k_v * accel * dt, -0.5 * self.max_speed, self.max_speed))
        return self.speed, 0.0, k_phi * self.max_angular_speed

    def normalised(self, action):
        return np.clip(np.asarray(action, dtype=float), -1.0, 1.0)


class Discrete6(ActionMode):
    """0 forward, 1 backward, 2 left, 3 right, 4 clockwise, 5 anticlockwise (6: no-op, if enabled)."""

    name = "discrete6"
    MOVES = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, -1), (0, 0, 1), (0, 0, 0))

    def __init__(self, *args, noop: bool = False):
        super().__init__(*args)
        self.space = spaces.Discrete(7 if noop else 6)

    def command(self, action, dt):
        f, s, r = self.MOVES[int(action)]
        return f * self.max_speed, s * self.max_speed, r * self.max_angular_speed

    def normalised(self, action):
        return np.asarray(self.MOVES[int(action)], dtype=float)


class Discrete7(Discrete6):
    """discrete6 plus a no-op (index 6)."""

    name = "discrete7"

    def __init__(self, *args):
        super().__init__(*args, noop=True)


class MultiDiscreteMode(ActionMode):
    """(forward, side, rotation), each in {0, 1, 2} meaning {-1, 0, +1} (the exploration study)."""

    name = "multidiscrete"

    def __init__(self, *args):
        super().__init__(*args)
        self.space = spaces.MultiDiscrete([3, 3, 3])

    def command(self, action, dt):
        f, s, r = (np.asarray(action, dtype=int) - 1).tolist()
        return f * self.max_speed, s * self.max_speed, r * self.max_angular_speed

    def normalised(self, action):
        return np.asarray(action, dtype=float) - 1.0


class DiffDrive(ActionMode):
    """Wheel speeds (right, left): forward [v, v], turn left [0.5v, -0.5v], turn right
    [-0.5v, 0.5v], stop [0, 0] (the physics-aware study's mobile base); track = 2·radius."""

    name = "diffdrive"
    WHEELS = ((1.0, 1.0), (0.5, -0.5), (-0.5, 0.5), (0.0, 0.0))

    def __init__(self, *args):
        super().__init__(*args)
        self.space = spaces.Discrete(4)

    def command(self, action, dt):
        right, left = (w * self.max_speed for w in self.WHEELS[int(action)])
        omega = (right - left) / (2.0 * self.radius)
        omega = max(-self.max_angular_speed, min(self.max_angular_speed, omega))
        return 0.5 * (right + left), 0.0, omega

    def normalised(self, action):
        return np.asarray(self.WHEELS[int(action)], dtype=float)


ACTION_MODES: dict[str, Callable[..., ActionMode]] = {
    m.name: m for m in (Continuous, Discrete6, Discrete7, MultiDiscreteMode, DiffDrive)
}


def make_action_mode(name: str, max_speed: float, max_angular_speed: float, radius: float) -> ActionMode:
    if name not in ACTION_MODES:
        raise ConfigError(["action_mode: " + unknown_name_message("action mode", name, list(ACTION_MODES))])
    return ACTION_MODES[name](max_speed, max_angular_speed, radius)
