"""A finished run as data: the numbered steps, the statistics, the outcome."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Literal

Outcome = Literal["exposed", "not_found", "unreachable", "halted", "ambiguous", "struck"]
ACTIVITIES = ("start", "preplan", "scan", "primary", "secondary", "evaluate", "stop")


def _finite(value: Any) -> Any:
    """`value` with every NaN or infinite float in it made null (JSON has neither)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


@dataclass(frozen=True)
class Step:
    """One line of the explanation listing, like the paper's 13 steps."""

    n: int
    activity: str  # one of ACTIVITIES
    region: str  # the operating domain's name, e.g. "top slice", "origin corner"
    reason: str  # why, in a sentence
    rule: str  # the rule that made the decision
    t_s: float  # simulated time at which the step began [s]


STRIKE_CAUSE_KEYS = ("strikes_undetected", "strikes_misplaced", "strikes_planner")
TRULY_EXPOSED_PCT = 95.0  # the truth's share of the exposure shell that counts as exposed


@dataclass(frozen=True)
class RunStats:
    """The paper's Figure 3-1 plus ours."""

    clips: int
    passed: int
    extensions: int
    excavated_pct: float
    primary_pct: float
    strikes: int
    min_clearance_m: float | None  # None when the primary never worked
    target_exposed_pct: float
    sim_time_s: float
    tool_changes: int
    ticks: int
    model_disagreement_m: float | None  # largest world-model vs truth face error of exposed objects
    floor_pct: float | None = None  # the narrowest trench exposing the target / site volume [%]
    time_floor_s: float | None = None  # that trench at the tools' rates + changes + one scan [s]
    # simulated time [s] halts cost (stow, return, redone work); None, and left out of the
    # JSON, for a run that was never halted
    halt_overhead_s: float | None = None
    # strikes by cause (issue 13): no scan reported the object; reported, but hit outside what
    # was believed; hit inside a believed envelope or tolerance zone (the supervisor's fault)
    strikes_undetected: int = 0
    strikes_misplaced: int = 0
    strikes_planner: int = 0
    # issue 28: the truth's verdict beside the claimed outcome (target_exposed_pct >= 95)
    true_exposed: bool = False
    # issue 29: the chance of at least one strike the supervisor predicted over its commands
    predicted_strike_risk: float = 0.0
    # issue 24: benches cut so an arm link fits its hole; the tool-aware floor (the auger's
    # part of the trench at least the auger's width, the air knife's the rest) / site [%]
    benches: int = 0
    tool_floor_pct: float | None = None


@dataclass(frozen=True)
class Strike:
    """A strike (issue 28): what was struck, by which command, and where it was believed."""

    command: str  # the command that struck, as the listing names it
    at_s: float  # simulated time of the report [s]
    contact: dict[str, float]  # where the tool met it, as a box [m]
    believed: str  # the known object whose envelope held the contact, or "nothing known"
    believed_bounds: dict[str, float] | None  # where the supervisor believed it [m]
    true_object: str | None = None  # the truth's name (the report's, from the ground)


@dataclass(frozen=True)
class RunResult:
    """Everything `rex run --json` prints."""

    world: str
    strategy: str
    rulebook: str
    seed: int
    outcome: Outcome
    reason: str
    steps: tuple[Step, ...]
    stats: RunStats
    # issue 28: what the close views showed of the target, and what they ruled out
    exposure_evidence: dict[str, Any] | None = None
    strike: Strike | None = None
    strike_risk: dict[str, Any] | None = None  # issue 29: the rate and its largest contributors

    def as_json(self) -> dict[str, Any]:
        """The JSON document, floats rounded so that the same run gives the same bytes."""
        doc = asdict(self)
        doc["steps"] = [
            {"n": s.n, "activity": s.activity, "region": s.region, "reason": s.reason,
             "rule": s.rule, "t_s": round(s.t_s, 1)}
            for s in self.steps
        ]
        for key in ("strike", "strike_risk"):
            if doc[key] is None:
                doc.pop(key)
        stats = doc["stats"]
        if stats.get("halt_overhead_s") is None:
            stats.pop("halt_overhead_s", None)
        for key, value in stats.items():
            if isinstance(value, float):  # JSON has no NaN: an unknown value is null
                stats[key] = round(value, 4) if math.isfinite(value) else None
        return _finite(doc)
