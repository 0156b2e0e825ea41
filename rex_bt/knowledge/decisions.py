"""A decision of the knowledge: what to do next, where, and which rule said so."""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.interface import Heading
from rex_bt.vocabulary import DecisionActivity
from rex_bt.world.geometry import Cuboid

SLIT_RULE = "keyhole::slit"  # the air-knife slit before the auger: it exposes nothing of the target


@dataclass(frozen=True)
class Decision:
    """One planned operating domain (or a transition), explained for the listing."""

    activity: DecisionActivity
    region: str  # the domain's name, e.g. "origin corner"
    rule: str  # the rule that fired
    reason: str  # why, in a sentence
    domain: Cuboid | None = None
    heading: Heading = "down"
    working_domain: str = ""  # for the secondary: the working domain it starts from
    lean_rad: float = 0.0  # a fallback's lean of the tool off plumb, away from the truck [rad]
