"""boxpush2d.physics.chipmunk: Chipmunk and pymunk.batch called from compiled code give what pymunk's
own Python calls give."""

import gc

import numpy as np
import pymunk
import pymunk.batch as pb
from numba import njit

from boxpush2d.envs.core import ARB_FIELDS, STATE_FIELDS, VEL_FIELDS
from boxpush2d.physics.chipmunk import (
    SpaceIO,
    read_arbiters,
    read_bodies,
    space_step,
    velocity_buffer,
    write_velocities,
)


def _space(n: int = 6) -> pymunk.Space:
    """n discs in a row, each touching the next, moving at different velocities."""
    space = pymunk.Space()
    space.gravity = (0.0, 0.0)
    for i in range(n):
        body = pymunk.Body(1.0 + i, 5.0)
        body.position = (0.95 * i, 0.1 * i)
        body.velocity = (1.0 - 0.3 * i, 0.2 * i)
        body.angular_velocity = 0.1 * i
        space.add(body, pymunk.Circle(body, 0.5))
    return space


def _batch_records(space: pymunk.Space) -> np.ndarray:
    buf = pb.Buffer()
    pb.get_space_bodies(space, STATE_FIELDS, buf)
    return np.frombuffer(buf.float_buf(), dtype=np.float64).reshape(-1, 6).copy()


@njit
def _steps(io, dt, n):
    for _ in range(n):
        space_step(io, dt)


def test_compiled_reads_and_steps_equal_pymunks_own():
    a, b = _space(), _space()
    io = SpaceIO(a, STATE_FIELDS, VEL_FIELDS, ARB_FIELDS)
    np.testing.assert_array_equal(read_bodies(io.io, 6), _batch_records(a))
    _steps(io.io, 0.01, 50)
    for _ in range(50):
        b.step(0.01)
    np.testing.assert_array_equal(read_bodies(io.io, 6), _batch_records(b))  # the same arithmetic, bit for bit
    ints, floats = read_arbiters(io.io, 3, 2)
    buf = pb.Buffer()
    pb.get_space_arbiters(b, ARB_FIELDS, buf)
    np.testing.assert_array_equal(floats, np.frombuffer(buf.float_buf(), dtype=np.float64).reshape(-1, 2))
    assert ints.shape[0] == len(b.shapes) - 1  # neighbours touch: one arbiter per pair in the row


def test_velocities_written_in_the_space_s_body_order():
    space = _space()
    io = SpaceIO(space, STATE_FIELDS, VEL_FIELDS, ARB_FIELDS)
    n = len(space.bodies)
    io.reserve_velocities(n)
    vel = velocity_buffer(io.io, n)
    vel[:] = np.arange(3 * n, dtype=float).reshape(n, 3)
    write_velocities(io.io)
    got = read_bodies(io.io, 6)[:, 3:6]
    np.testing.assert_array_equal(got, np.arange(3 * n, dtype=float).reshape(n, 3))
    io.reserve_velocities(10 * n)  # a larger array, the old one freed once
    velocity_buffer(io.io, n)[:] = 1.0
    write_velocities(io.io)
    assert [tuple(body.velocity) for body in space.bodies] == [(1.0, 1.0)] * n


def test_settle_integrates_nothing_and_many_spaces_come_and_go():
    space = _space()
    io = SpaceIO(space, STATE_FIELDS, VEL_FIELDS, ARB_FIELDS)
    before = read_bodies(io.io, 6).copy()
    io.settle()
    np.testing.assert_array_equal(read_bodies(io.io, 6), before)
    for _ in range(50):  # each frees its C arrays exactly once
        other = SpaceIO(_space(3), STATE_FIELDS, VEL_FIELDS, ARB_FIELDS)
        other.reserve_velocities(100)
        del other
    gc.collect()


def test_the_core_times_chipmunk_inside_its_compiled_steps():
    import gymnasium as gym

    import boxpush2d  # noqa: F401

    env = gym.make("boxpush2d/Push-v0")
    env.reset(seed=0)
    core = env.unwrapped.core
    spent = core.physics_seconds[0]
    for _ in range(20):
        env.step(0)
    assert core.physics_seconds[0] > spent
