"""The number types of the scene schema, with the bounds that keep a scene simulable.

Units are SI: metres, kilograms, seconds, radians.
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import Field

from boxpush2d.config import MAX_ARENA_SIDE

PosFloat = Annotated[float, Field(gt=0)]
# Bounds that keep a user's number from deciding a huge allocation (grids and rays are sized from
# the arena) or a meaningless one (an angle of 1e20 rad has no float resolution left).
MAX_ANGLE = 4 * math.pi  # [rad]
Side = Annotated[float, Field(gt=0, le=MAX_ARENA_SIDE)]
Angle = Annotated[float, Field(ge=-MAX_ANGLE, le=MAX_ANGLE)]  # [rad]
# Physical ranges outside which no env can simulate the scene (a 1e-9 m wall forces a 1e-10 s step).
MIN_FEATURE = 0.01  # [m] the thinnest box side, wall, obstacle side or agent radius
Feature = Annotated[float, Field(ge=MIN_FEATURE, le=MAX_ARENA_SIDE)]  # [m]
Speed = Annotated[float, Field(gt=0, le=100.0)]  # [m/s] or [rad/s]
Mass = Annotated[float, Field(gt=0, le=1e6)]  # [kg]
Friction = Annotated[float, Field(ge=0.0, le=2.0)]  # Coulomb coefficient, dimensionless
Vec2 = tuple[float, float]
Size2 = tuple[Feature, Feature]
Polygon = Annotated[tuple[Vec2, ...], Field(min_length=3)]
Color = tuple[
    Annotated[int, Field(ge=0, le=255)],
    Annotated[int, Field(ge=0, le=255)],
    Annotated[int, Field(ge=0, le=255)],
]
