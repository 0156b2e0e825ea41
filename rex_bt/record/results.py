"""A finished run as data: the numbered steps, the statistics, the outcome."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Literal

from rex_bt.vocabulary import WORK_ACTIVITIES
from robot.tools.registry import label_of

Outcome = Literal["exposed", "not_found", "unreachable", "halted", "ambiguous", "struck"]
ACTIVITIES = ("start", "preplan", *WORK_ACTIVITIES, "evaluate", "stop")  # a step's activity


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
    target_exposed_pct: float | None  # None: the ground tells no truth (rex_bt.oracle)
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
    true_exposed: bool | None = False  # None: the truth is unknown
    # issue 29: the chance of at least one strike the supervisor predicted over its commands
    predicted_strike_risk: float = 0.0
    # issue 23: each excavator's share of the soil removed [%], by tool name; None, and left out
    # of the JSON, unless the truck carries a tool beyond the paper's (or the truth is unknown)
    removed_pct_by_tool: dict[str, float] | None = None

    def tool_shares(self) -> list[tuple[str, float]]:
        """(label, share of the removed soil [%]) of each excavator; empty if not reported."""
        return [(label_of(t), pct) for t, pct in (self.removed_pct_by_tool or {}).items()]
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
class Pause:
    """Motion paused by `guard` from `start_s` to `end_s` [s] (None: still paused at the end)."""

    guard: str
    detail: str  # the guard's own words, "a person is inside the danger zone"
    start_s: float
    end_s: float | None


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
    pauses: tuple[Pause, ...] = ()  # a guard paused motion (a person in the danger zone)
    # statistics a log without its result line cannot tell (`rex report`), by RunStats name
    unknown: tuple[str, ...] = ()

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
        for key in ("pauses", "unknown"):  # left out when empty, as before either existed
            if not doc[key]:
                doc.pop(key)
        if self.pauses:
            doc["pauses"] = [{**p, "start_s": round(p["start_s"], 1),
                              "end_s": None if p["end_s"] is None else round(p["end_s"], 1)}
                             for p in doc["pauses"]]
        stats = doc["stats"]
        for key in ("halt_overhead_s", "removed_pct_by_tool"):
            if stats.get(key) is None:
                stats.pop(key, None)
        if stats.get("removed_pct_by_tool") is not None:
            stats["removed_pct_by_tool"] = {t: round(v, 4) for t, v in
                                            stats["removed_pct_by_tool"].items()}
        for key, value in stats.items():
            if isinstance(value, float):  # JSON has no NaN: an unknown value is null
                stats[key] = round(value, 4) if math.isfinite(value) else None
        return _finite(doc)
