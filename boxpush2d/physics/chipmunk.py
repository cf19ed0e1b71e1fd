"""Chipmunk's C functions for compiled code: a decision's physics steps without a Python call each.

Description:
    pymunk's extension module exports Chipmunk and pymunk.batch's C iterators. Loaded once more
    through ctypes (the same library, the same process), they can be called from numba's nopython
    code: `cpSpaceStep`, `cpSpaceEachBody` with pymunk.batch's body getter and setter,
    `cpSpaceEachCachedArbiter` with its arbiter getter, `cpConstraintSetMaxForce`, and the clock.
    The functions' addresses and every pointer travel as 64-bit integers in one array (x86-64 and
    AArch64 pass pointers and integers in the same registers), so that the kernels calling them hold
    no process-specific constant and numba can cache them.
    `SpaceIO` owns the batched-data records of one Space (float and integer arrays allocated by
    pymunk's own C allocator, so that a growing array is reallocated by C, never over numpy memory)
    and gives the compiled code their addresses.
    Python-side bookkeeping that pymunk's `Space.step` does (checking new bodies' masses, releasing
    removed shapes, queued adds and removes, post-step callbacks) is not done by `cpSpaceStep`:
    whoever changes the Space from Python calls `settle` (a `Space.step(0)`, which Chipmunk does not
    integrate) before the next compiled step.
"""

from __future__ import annotations

import ctypes
import time
import weakref

import numpy as np
import pymunk
import pymunk._chipmunk as _chipmunk
from llvmlite import ir
from numba import carray, njit, types
from numba.extending import intrinsic

_ffi, _lib = _chipmunk.ffi, _chipmunk.lib
_SO = ctypes.CDLL(_chipmunk.__file__)  # the library pymunk loaded: the same handle, the same process
CLOCK_MONOTONIC = time.CLOCK_MONOTONIC  # the platform's id for clock_gettime


def _function_address(lib: ctypes.CDLL, name: str) -> int:
    return ctypes.cast(getattr(lib, name), ctypes.c_void_p).value


def address(cdata) -> int:
    return int(_ffi.cast("uintptr_t", cdata))


@intrinsic
def load_i32(typingctx, addr):
    """The int32 at address `addr`."""

    def codegen(context, builder, sig, args):
        ptr = builder.inttoptr(args[0], context.get_value_type(types.CPointer(types.int32)))
        return builder.load(ptr)

    return types.int32(types.uint64), codegen


@intrinsic
def store_i32(typingctx, addr, value):
    """Stores int32 `value` at address `addr`."""

    def codegen(context, builder, sig, args):
        ptr = builder.inttoptr(args[0], context.get_value_type(types.CPointer(types.int32)))
        builder.store(args[1], ptr)
        return context.get_dummy_value()

    return types.none(types.uint64, types.int32), codegen


def _array_data(item):
    """Codegen: the data pointer of the pymunk.batch array at args[0] (its `arr` field, after `num` and
    `max`), as a pointer to `item`."""

    def codegen(context, builder, sig, args):
        field = builder.inttoptr(builder.add(args[0], context.get_constant(types.uint64, 8)),
                                 context.get_value_type(types.CPointer(types.uint64)))  # fmt: skip
        return builder.inttoptr(builder.load(field), context.get_value_type(types.CPointer(item)))

    return codegen


@intrinsic
def f64_array_data(typingctx, addr):
    """The data of the pmFloatArray at `addr`."""
    return types.CPointer(types.float64)(types.uint64), _array_data(types.float64)


@intrinsic
def u64_array_data(typingctx, addr):
    """The data of the pmIntArray at `addr` (uintptr_t entries)."""
    return types.CPointer(types.uint64)(types.uint64), _array_data(types.uint64)


_I64, _I32, _F64 = ir.IntType(64), ir.IntType(32), ir.DoubleType()


def _call(builder, address, ret, params, args):
    """Calls the C function at `address` (the addresses travel as data, so that kernels calling them
    can be cached)."""
    fnty = ir.FunctionType(ir.VoidType() if ret is None else ret, params)
    return builder.call(builder.inttoptr(address, fnty.as_pointer()), args)


@intrinsic
def _call_ppp(typingctx, fn, a, b, c):
    """void fn(ptr, ptr, ptr): cpSpaceEachBody, cpSpaceEachCachedArbiter."""

    def codegen(context, builder, sig, args):
        _call(builder, args[0], None, [_I64, _I64, _I64], args[1:])
        return context.get_dummy_value()

    return types.none(types.uint64, types.uint64, types.uint64, types.uint64), codegen


@intrinsic
def _call_pd(typingctx, fn, a, x):
    """void fn(ptr, double): cpSpaceStep, cpConstraintSetMaxForce."""

    def codegen(context, builder, sig, args):
        _call(builder, args[0], None, [_I64, _F64], args[1:])
        return context.get_dummy_value()

    return types.none(types.uint64, types.uint64, types.float64), codegen


@intrinsic
def _call_clock(typingctx, fn, clock, ts):
    """int clock_gettime(int, ptr)."""

    def codegen(context, builder, sig, args):
        return _call(builder, args[0], _I32, [_I32, _I64], args[1:])

    return types.int32(types.uint64, types.int32, types.uint64), codegen


class SpaceIO:
    """The addresses that compiled code needs to step one Space and read and write its bodies and
    contacts through pymunk.batch's C iterators (see the module docstring).

    `io` is the uint64 vector passed to the kernels (its entries are named below SpaceIO: SPACE, ...):
    the Space; pymunk.batch's body getter, body setter and arbiter getter; the state, velocity and
    arbiter records (data, float array, int array each); Chipmunk's step, body and arbiter iterators
    and constraint force setter, and the clock."""

    def __init__(self, space: pymunk.Space, state_fields, vel_fields, arb_fields):
        self.space = space
        self._keep = []
        arrays = []

        def record(fields, floats: int = 64):
            data = _ffi.new("pmBatchedData *")
            data.fields = fields.value
            data.floatArray = _lib.pmFloatArrayNew(floats)
            data.intArray = _lib.pmIntArrayNew(16)
            self._keep.append(data)
            arrays.append((data.floatArray, data.intArray))
            return [address(data), address(data.floatArray), address(data.intArray)]

        fn = [address(_ffi.addressof(_lib, name)) for name in
              ("pmSpaceBodyGetIteratorFuncBatched", "pmSpaceBodySetIteratorFuncBatched",
               "pmSpaceArbiterIteratorFuncBatched")]  # fmt: skip
        calls = [
            _function_address(_SO, name)
            for name in ("cpSpaceStep", "cpSpaceEachBody", "cpSpaceEachCachedArbiter", "cpConstraintSetMaxForce")
        ]
        calls.append(_function_address(ctypes.CDLL(None), "clock_gettime"))
        self.io = np.array([address(space._space), *fn, *record(state_fields), *record(vel_fields),
                            *record(arb_fields), *calls], dtype=np.uint64)  # fmt: skip
        self._vel = self._keep[1]
        self._arrays = arrays
        self._finalizer = weakref.finalize(self, _free, arrays)

    def reserve_velocities(self, records: int) -> None:
        """Room for `records` velocity records (written in place by the kernels, never pushed)."""
        need = 3 * records
        arr = self._vel.floatArray
        if arr.max < need:
            self._vel.floatArray = _lib.pmFloatArrayNew(2 * need)
            self.io[VEL_F] = address(self._vel.floatArray)
            self._arrays[1] = (self._vel.floatArray, self._arrays[1][1])  # the finalizer frees what is held now
            _lib.pmFloatArrayFree(arr)

    def settle(self) -> None:
        """pymunk's bookkeeping after the Space was changed from Python, without integrating."""
        self.space.step(0.0)


def _free(arrays) -> None:
    for f, i in arrays:
        _lib.pmFloatArrayFree(f)
        _lib.pmIntArrayFree(i)


def constraint_address(constraint: pymunk.Constraint) -> int:
    return address(constraint._constraint)


# io's entries (SpaceIO.io)
SPACE, GET, SET, ARB, ST_DATA, ST_F, ST_I, VEL_DATA, VEL_F, VEL_I, ARB_DATA, ARB_F, ARB_I = range(13)
STEP, EACH_BODY, EACH_ARB, SET_FORCE, CLOCK = range(13, 18)


@njit(cache=True)
def space_step(io, dt) -> None:
    _call_pd(io[STEP], io[SPACE], dt)


@njit(cache=True)
def set_max_force(io, constraint, force) -> None:
    _call_pd(io[SET_FORCE], constraint, force)


@njit(cache=True)
def now(io, ts) -> float:
    """[s] the monotonic clock, through the int64[2] scratch `ts`."""
    _call_clock(io[CLOCK], np.int32(CLOCK_MONOTONIC), np.uint64(ts.ctypes.data))
    return ts[0] + ts[1] * 1e-9


@njit(cache=True)
def read_bodies(io, width):
    """Every body's record, `width` floats each in pymunk.batch's packing: a view of C memory, valid
    until the next read."""
    store_i32(io[ST_F], np.int32(0))
    store_i32(io[ST_I], np.int32(0))
    _call_ppp(io[EACH_BODY], io[SPACE], io[GET], io[ST_DATA])
    return carray(f64_array_data(io[ST_F]), (load_i32(io[ST_F]) // width, width))


@njit(cache=True)
def velocity_buffer(io, records):
    """The velocity records' memory (records x 3), written in place before `write_velocities`."""
    return carray(f64_array_data(io[VEL_F]), (records, 3))


@njit(cache=True)
def write_velocities(io):
    """Every body's (vx, vy, omega) from the velocity buffer, in the Space's body order."""
    store_i32(io[VEL_F], np.int32(0))  # the setter reads from the start
    _call_ppp(io[EACH_BODY], io[SPACE], io[SET], io[VEL_DATA])


@njit(cache=True)
def read_arbiters(io, ints, floats):
    """The Space's cached arbiters: (ints (M, `ints`) uintptr entries, floats (M, `floats`)), views of C memory."""
    store_i32(io[ARB_F], np.int32(0))
    store_i32(io[ARB_I], np.int32(0))
    _call_ppp(io[EACH_ARB], io[SPACE], io[ARB], io[ARB_DATA])
    m = load_i32(io[ARB_I]) // ints
    return carray(u64_array_data(io[ARB_I]), (m, ints)), carray(f64_array_data(io[ARB_F]), (m, floats))


__all__ = ["SpaceIO", "constraint_address", "now", "read_arbiters", "read_bodies", "set_max_force", "space_step",
           "velocity_buffer", "write_velocities"]  # fmt: skip
