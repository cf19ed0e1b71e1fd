"""Action modes, chosen by name: each turns a batch of policy actions into commands for the agents' drives.

A mode serves N worlds at once (N = 1 for one env): `command(actions, dt)` takes actions of shape
(N, ...) and gives (forward [m/s], left [m/s], turn rate [rad/s]) arrays in each agent's frame for
the force-limited servo of `World.drive`; none sets a velocity directly. Per-world limits live in
arrays that `set_limits` fills when a world gets a new scene; `reset` forgets per-episode state.
`check` refuses actions outside the action space with a ValueError that names the value and the space.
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

    def __init__(self, max_speed: float, max_angular_speed: float, radius: float, n: int = 1):
        self.max_speed = np.full(n, float(max_speed))  # [m/s]
        self.max_angular_speed = np.full(n, float(max_angular_speed))  # [rad/s]
        self.radius = np.full(n, float(radius))  # [m]

    def set_limits(self, i: int, max_speed: float, max_angular_speed: float, radius: float) -> None:
        self.max_speed[i], self.max_angular_speed[i], self.radius[i] = max_speed, max_angular_speed, radius

    def reset(self, worlds=None) -> None:
        """Forget state from the previous episode (of every world, or of `worlds`)."""

    def command(self, actions: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(forward, left, turn rate), each (N,), for one decision of every world."""
        raise NotImplementedError

    def normalised(self, actions: np.ndarray) -> np.ndarray:
        """The actions in [-1, 1] per component, (N, k), for costs such as `action`."""
        raise NotImplementedError

    def check(self, actions: np.ndarray, who: str = "") -> np.ndarray:
        """The actions as an (N, ...) array, or a ValueError naming the first one outside the space."""
        return _check(self.space, actions, who)


def _refuse(space: spaces.Space, value, who: str) -> ValueError:
    where = f" of {who}" if who else ""
    return ValueError(f"action{where} {value!r} is outside the action space {space}")


def _check(space: spaces.Space, actions, who: str) -> np.ndarray:
    shape = space.shape or ()
    try:
        a = np.asarray(actions)
    except (TypeError, ValueError):  # ragged or not numeric
        raise _refuse(space, actions, who) from None
    k = len(shape)
    if a.dtype.kind not in "biuf" or a.size == 0 or a.ndim < k or a.shape[a.ndim - k :] != shape:
        raise _refuse(space, actions, who)
    a = a.reshape(-1, *shape)
    if isinstance(space, spaces.Discrete) and a.dtype.kind in "iu" and a.min() >= 0 and a.max() < space.n:
        return a  # the common case, whole integer actions in range: two reductions instead of the masks below
    if isinstance(space, spaces.Box):
        with np.errstate(invalid="ignore"):
            bad = ~(np.isfinite(a) & (a >= space.low) & (a <= space.high))
    else:
        high = space.n if isinstance(space, spaces.Discrete) else space.nvec
        with np.errstate(invalid="ignore"):
            bad = (
                ~(np.isfinite(a) & (a == np.round(a)) & (a >= 0) & (a < high))
                if a.dtype.kind == "f"
                else ~((a >= 0) & (a < high))
            )
    bad = bad.reshape(len(a), -1).any(axis=1)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        value = a[k].tolist() if a.ndim > 1 else a[k].item()
        raise _refuse(space, value, f"{who} {k}".strip() if len(a) > 1 else who)
    return a


def check_batch(space: spaces.Space, actions, n: int, who: str = "env") -> np.ndarray:
    """One action per env of N: the (N, ...) array, or a ValueError naming the shape or the first
    env whose action is outside the space."""
    a = np.asarray(actions)
    if a.shape[:1] != (n,):
        raise ValueError(f"expected {n} actions (one per env) of {space}, got an array of shape {a.shape}")
    return _check(space, a, who)


class Continuous(ActionMode):
    """(k_phi, k_v) in [-1, 1]^2: turn rate k_phi·omega_max and forward acceleration k_v·a_max,
    integrated over the decision as in the box study's Eq. 2 (v <- v + k_v dt)."""

    name = "continuous"
    ACCEL_TIME = 0.5  # [s] from standstill to top speed at k_v = 1

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.speed = np.zeros(len(self.max_speed))

    def reset(self, worlds=None):
        self.speed[slice(None) if worlds is None else worlds] = 0.0

    def command(self, actions, dt):
        k = np.clip(np.asarray(actions, dtype=float), -1.0, 1.0)
        accel = self.max_speed / self.ACCEL_TIME
        self.speed = np.clip(self.speed + k[:, 1] * accel * dt, -0.5 * self.max_speed, self.max_speed)
        return self.speed.copy(), np.zeros(len(k)), k[:, 0] * self.max_angular_speed

    def normalised(self, actions):
        return np.clip(np.asarray(actions, dtype=float), -1.0, 1.0)


class Discrete6(ActionMode):
    """0 forward, 1 backward, 2 left, 3 right, 4 clockwise, 5 anticlockwise (6: no-op, if enabled)."""

    name = "discrete6"
    MOVES = np.array(((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, -1), (0, 0, 1), (0, 0, 0)), dtype=float)

    def __init__(self, *args, noop: bool = False, **kw):
        super().__init__(*args, **kw)
        self.space = spaces.Discrete(7 if noop else 6)

    def command(self, actions, dt):
        m = self.MOVES[np.asarray(actions, dtype=np.int64).reshape(-1)]
        return m[:, 0] * self.max_speed, m[:, 1] * self.max_speed, m[:, 2] * self.max_angular_speed

    def normalised(self, actions):
        return self.MOVES[np.asarray(actions, dtype=np.int64).reshape(-1)]


class Discrete7(Discrete6):
    """discrete6 plus a no-op (index 6)."""

    name = "discrete7"

    def __init__(self, *args, **kw):
        super().__init__(*args, noop=True, **kw)


class MultiDiscreteMode(ActionMode):
    """(forward, side, rotation), each in {0, 1, 2} meaning {-1, 0, +1} (the exploration study)."""

    name = "multidiscrete"

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.space = spaces.MultiDiscrete([3, 3, 3])

    def command(self, actions, dt):
        m = np.asarray(actions, dtype=np.int64).reshape(-1, 3) - 1
        return m[:, 0] * self.max_speed, m[:, 1] * self.max_speed, m[:, 2] * self.max_angular_speed

    def normalised(self, actions):
        return np.asarray(actions, dtype=float).reshape(-1, 3) - 1.0


class DiffDrive(ActionMode):
    """Wheel speeds (right, left): forward [v, v], turn left [0.5v, -0.5v], turn right
    [-0.5v, 0.5v], stop [0, 0] (the physics-aware study's mobile base); track = 2·radius."""

    name = "diffdrive"
    WHEELS = np.array(((1.0, 1.0), (0.5, -0.5), (-0.5, 0.5), (0.0, 0.0)))

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        self.space = spaces.Discrete(4)

    def command(self, actions, dt):
        w = self.WHEELS[np.asarray(actions, dtype=np.int64).reshape(-1)]
        right, left = w[:, 0] * self.max_speed, w[:, 1] * self.max_speed
        omega = np.clip((right - left) / (2.0 * self.radius), -self.max_angular_speed, self.max_angular_speed)
        return 0.5 * (right + left), np.zeros(len(w)), omega

    def normalised(self, actions):
        return self.WHEELS[np.asarray(actions, dtype=np.int64).reshape(-1)]


ACTION_MODES: dict[str, Callable[..., ActionMode]] = {
    m.name: m for m in (Continuous, Discrete6, Discrete7, MultiDiscreteMode, DiffDrive)
}


def make_action_mode(name: str, max_speed: float, max_angular_speed: float, radius: float, n: int = 1) -> ActionMode:
    if name not in ACTION_MODES:
        raise ConfigError(["action_mode: " + unknown_name_message("action mode", name, list(ACTION_MODES))])
    return ACTION_MODES[name](max_speed, max_angular_speed, radius, n=n)
