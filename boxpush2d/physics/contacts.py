"""The contact ledger: which pairs touch during a physics step, which began, and how hard."""

from __future__ import annotations

from dataclasses import dataclass, field

# Pair kinds are ordered so that a pair reads the same whichever body reported it.
KIND_ORDER = {"agent": 0, "box": 1, "obstacle": 2, "wall": 3}


@dataclass(frozen=True)
class Contact:
    a: str  # name of the first body (the lower kind in agent < box < obstacle < wall)
    b: str
    kind: str  # e.g. "agent-obstacle", "box-wall", "agent-box"
    impulse: float  # [N s] magnitude of the total impulse in the step
    began: bool  # True when the pair was not touching in the previous step


@dataclass
class ContactLedger:
    contacts: list[Contact] = field(default_factory=list)

    def touching(self, kind: str | None = None, name: str | None = None) -> list[Contact]:
        return [c for c in self.contacts if (kind is None or c.kind == kind) and (name is None or name in (c.a, c.b))]

    def began(self, kind: str | None = None, name: str | None = None) -> list[Contact]:
        return [c for c in self.touching(kind, name) if c.began]

    def any(self, kinds: tuple[str, ...], name: str | None = None) -> bool:
        return any(c.kind in kinds and (name is None or name in (c.a, c.b)) for c in self.contacts)

    def pairs(self) -> set[tuple[str, str]]:
        return {(c.a, c.b) for c in self.contacts}


def pair_key(name_a: str, kind_a: str, name_b: str, kind_b: str) -> tuple[str, str, str]:
    """(first, second, 'kind-kind') in canonical order."""
    if (KIND_ORDER[kind_a], name_a) > (KIND_ORDER[kind_b], name_b):
        name_a, kind_a, name_b, kind_b = name_b, kind_b, name_a, kind_a
    return name_a, name_b, f"{kind_a}-{kind_b}"
