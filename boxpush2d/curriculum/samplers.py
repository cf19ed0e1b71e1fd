"""ML-Agents samplers: the value of an env parameter, a constant or a distribution to draw from."""

from __future__ import annotations

import math
from typing import Annotated, Any

import numpy as np
from pydantic import AfterValidator, BaseModel, Field, field_validator, model_validator

from boxpush2d.config import Closed, unknown_name_message

# The keys of sampler_parameters each sampler_type takes, as in ML-Agents.
SAMPLER_KEYS: dict[str, tuple[str, ...]] = {
    "constant": ("value",),
    "uniform": ("min_value", "max_value"),
    "multirangeuniform": ("intervals",),
    "gaussian": ("mean", "st_dev"),
}
# ML-Agents' defaults for the keys a file leaves out, so its files load unchanged.
DEFAULTS: dict[str, Any] = {
    "value": 0.0,
    "min_value": 0.0,
    "max_value": 1.0,
    "intervals": ((0.0, 1.0),),
    "mean": 1.0,
    "st_dev": 1.0,
}
_SCALARS = (bool, int, float, str)


def _check_plain(v: Any) -> Any:
    """A constant: a number, string or bool, or a list of them (e.g. a box size)."""
    items = v if isinstance(v, list | tuple) else [v]
    for x in items:
        if not isinstance(x, _SCALARS):
            raise ValueError(f"must be a number, string, bool or a list of them (got {type(x).__name__})")
        if isinstance(x, float) and not math.isfinite(x):
            raise ValueError("must be a finite number (got NaN or infinity)")
    return list(v) if isinstance(v, list | tuple) else v


Plain = Annotated[Any, AfterValidator(_check_plain)]


def as_int(x: float) -> int:
    """Round half up (Python's round() goes to even, which would bias integer draws)."""
    return int(math.floor(x + 0.5))


class SamplerParameters(Closed):
    """The union of every sampler's keys; `Sampler` checks that they fit its sampler_type."""

    value: Plain | None = None
    min_value: float | None = None
    max_value: float | None = None
    intervals: list[tuple[float, float]] | None = None
    mean: float | None = None
    st_dev: Annotated[float, Field(ge=0)] | None = None
    seed: int | None = None  # ML-Agents' per-sampler seed: accepted; draws use the caller's rng


class Sampler(Closed):
    """`{sampler_type, sampler_parameters}` as in ML-Agents, or a plain value (a constant)."""

    sampler_type: str
    sampler_parameters: SamplerParameters
    integer: bool = False  # ours, not ML-Agents': round draws to int (e.g. n_obstacles)

    @model_validator(mode="before")
    @classmethod
    def _plain_is_constant(cls, data: Any) -> Any:
        if isinstance(data, dict | BaseModel):
            return data
        if data is None:
            raise ValueError("a value is required: a number, string, bool, list or a sampler")
        return {"sampler_type": "constant", "sampler_parameters": {"value": _check_plain(data)}}

    @field_validator("sampler_type")
    @classmethod
    def _known_type(cls, v: str) -> str:
        if v not in SAMPLER_KEYS:
            raise ValueError(unknown_name_message("sampler_type", v, list(SAMPLER_KEYS)))
        return v

    @model_validator(mode="after")
    def _fits_type(self) -> Sampler:
        keys = SAMPLER_KEYS[self.sampler_type]
        wrong = sorted(self.sampler_parameters.model_fields_set - {*keys, "seed"})
        if wrong:
            raise ValueError(
                f"sampler_parameters: a {self.sampler_type} sampler takes {', '.join(keys)}, not {', '.join(wrong)}"
            )
        if self.sampler_type == "uniform" and self.param("min_value") > self.param("max_value"):
            raise ValueError(
                f"sampler_parameters: min_value {self.param('min_value')} is greater than "
                f"max_value {self.param('max_value')}"
            )
        if self.sampler_type == "multirangeuniform":
            intervals = self.param("intervals")
            if not intervals:
                raise ValueError("sampler_parameters.intervals: give at least one [min, max]")
            for a, b in intervals:
                if a > b:
                    raise ValueError(f"sampler_parameters.intervals: [{a}, {b}] has min > max")
        if self.integer and self.sampler_type == "constant":
            v = self.param("value")
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise ValueError("integer: only numbers can be rounded")
        return self

    def param(self, key: str) -> Any:
        given = getattr(self.sampler_parameters, key)
        return DEFAULTS[key] if given is None else given

    @property
    def is_constant(self) -> bool:
        return self.sampler_type == "constant"

    def draw(self, rng: np.random.Generator) -> Any:
        kind = self.sampler_type
        if kind == "constant":
            x = self.param("value")
        elif kind == "uniform":
            x = float(rng.uniform(self.param("min_value"), self.param("max_value")))
        elif kind == "gaussian":
            x = float(rng.normal(self.param("mean"), self.param("st_dev")))
        else:
            # As ML-Agents' MultiRangeUniformSampler: an interval by its share of the total length.
            iv = np.asarray(self.param("intervals"), dtype=float)
            lengths = iv[:, 1] - iv[:, 0]
            total = lengths.sum()
            p = lengths / total if total > 0 else None
            a, b = iv[rng.choice(len(iv), p=p)]
            x = float(rng.uniform(a, b))
        return as_int(x) if self.integer else x

    def describe(self) -> str:
        """A short text for logs and curriculum.csv: the constant, or `uniform(0, 1)`."""
        if self.is_constant:
            return str(self.param("value"))
        args = ", ".join(str(self.param(k)) for k in SAMPLER_KEYS[self.sampler_type])
        return f"{self.sampler_type}({args})" + (" rounded" if self.integer else "")
