"""Fallback knowledge: when a plan cannot be worked, the next alternative to try, and why.

Each alternative is a function of the run's failed attempts (the plan that failed first, then the
alternatives already tried) and a read-only view of what the supervisor knows. It returns the next
alternative `Decision` (its rule `fallback::<name>`, its reason in a sentence), or None when it has
nothing left to offer; the tree then tries the next kind, and only after the last one ends the run
`unreachable` (or `not_found`) with the reason `give_up_reason` composes.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from rex_bt.interface import Heading
from rex_bt.knowledge.decisions import SLIT_RULE, Decision
from rex_bt.knowledge.planning import Planner
from rex_bt.knowledge.site_frame import uncovered_spans
from rex_bt.vocabulary import ActivityName, DecisionActivity, TransitionOutcome
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import m_to_in
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import LOCATE_SIGMAS

FALLBACK = "fallback::"
SCAN_CLOSE_STANDOFF_M = 0.02  # the closest the array may sweep over the soil [m]
HORIZONTAL = ("+x", "-x", "+y", "-y")
REFUSED = "refused:"  # how the zone guard's refusals begin (rex_bt.safety.interrupted)
LEANS_RAD = (math.radians(15.0), math.radians(30.0))  # the auger's leans off plumb, in turn


@dataclass(frozen=True)
class Attempt:
    """One plan that could not be worked: whose, which rule made it, why not, what it left."""

    activity: ActivityName
    rule: str  # the rule that made the plan (a `fallback::` rule for an alternative)
    failure: str  # why it could not be worked, in a sentence
    decision: Decision | None = None  # None when no plan reached it (an evaluation's verdict)
    undone: tuple[Cuboid, ...] = ()  # the volumes it left unworked
    outcome: TransitionOutcome = "unreachable"  # how the run ends if no alternative helps

    @property
    def is_alternative(self) -> bool:
        """True for an alternative's failure, False for the plan the rules made first."""
        return self.rule.startswith(FALLBACK)


@dataclass(frozen=True)
class FallbackView:
    """What the alternatives may read: the beliefs, the planner, the scanner, the truck."""

    model: WorldModel
    planner: Planner
    standoff_m: float  # the scanner's usual stand-off over the soil [m]
    truck_xy_m: tuple[float, float]  # the truck's place in the site frame [m]
    offered: tuple[Decision, ...] = ()  # the alternatives offered so far in the run


Alternative = Callable[[Sequence[Attempt], FallbackView], Decision | None]


def episode(attempts: Sequence[Attempt]) -> list[Attempt]:
    """The attempts since the last plan the rules made: that plan, then its alternatives."""
    for k in range(len(attempts) - 1, -1, -1):
        if not attempts[k].is_alternative:
            return list(attempts[k:])
    return list(attempts)


def _origin(attempts: Sequence[Attempt]) -> Attempt | None:
    chain = episode(attempts)
    return chain[0] if chain else None


def _tried(attempts: Sequence[Attempt], rule: str) -> list[Attempt]:
    return [a for a in episode(attempts) if a.rule == rule]


def _away_headings(region: Cuboid, truck_xy_m: tuple[float, float]) -> list[Heading]:
    """Horizontal headings pointing away from the truck, the steeper one first.

    Pushing away, the arm reaches out with the tool's length ahead of the wrist, so a face it
    cannot reach plumb from above it may reach level.
    """
    c = region.center
    dx, dy = c[0] - truck_xy_m[0], c[1] - truck_xy_m[1]
    along_x: Heading = "+x" if dx >= 0 else "-x"
    along_y: Heading = "+y" if dy >= 0 else "-y"
    return [along_x, along_y] if abs(dx) >= abs(dy) else [along_y, along_x]


def _retarget(origin: Decision, rule: str, why: str, heading: Heading,
              activity: DecisionActivity | None = None, undone: tuple[Cuboid, ...] = (),
              lean_rad: float = 0.0) -> Decision:
    region = origin.domain
    if undone and region is not None:  # only what is left, and never beyond the plan's domain
        region = _hull(undone).intersection(region) or region
    return Decision(activity or origin.activity, origin.region, rule, why, region, heading,
                    origin.working_domain, lean_rad)


def _hull(boxes: tuple[Cuboid, ...]) -> Cuboid:
    lo = tuple(min(b.lo[k] for b in boxes) for k in range(3))
    hi = tuple(max(b.hi[k] for b in boxes) for k in range(3))
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))


def _headings_tried(attempts: Sequence[Attempt]) -> set[str]:
    return {a.decision.heading for a in episode(attempts) if a.decision is not None}


def _worked_plan(attempts: Sequence[Attempt], activity: str) -> Attempt | None:
    """The first failed plan of `activity` in this episode that had a domain to work."""
    origin = _origin(attempts)
    if origin is None or origin.activity != activity or origin.decision is None:
        return None
    if origin.decision.domain is None:
        return None
    return origin


def _refused(attempts: Sequence[Attempt]) -> bool:
    """The last failure was the zone guard's: the volume, not the pose, was wrong."""
    return bool(attempts) and attempts[-1].failure.startswith(REFUSED)


def primary_lean(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """The auger leaning off plumb, away from the truck: its point reaches farther and deeper."""
    origin = _worked_plan(attempts, "primary")
    if origin is None or origin.decision is None or origin.decision.heading != "down":
        return None
    if _refused(attempts):
        return None
    leant = {a.decision.lean_rad for a in episode(attempts) if a.decision is not None}
    for lean in LEANS_RAD:
        if lean not in leant:
            return _retarget(
                origin.decision, FALLBACK + "primary_lean",
                f"the auger could not work the {origin.decision.region} plumb "
                f"({_short(attempts[-1].failure)}): lean it {math.degrees(lean):.0f} deg "
                "away from the truck",
                "down", undone=origin.undone, lean_rad=lean)
    return None


def lean_axis(decision: Decision, point_xy_m: tuple[float, float],
              truck_xy_m: tuple[float, float]) -> tuple[float, float, float] | None:
    """The tool axis of a leaning decision at a point: down, tilted away from the truck."""
    if decision.lean_rad == 0.0:
        return None
    dx, dy = point_xy_m[0] - truck_xy_m[0], point_xy_m[1] - truck_xy_m[1]
    norm = math.hypot(dx, dy) or 1.0
    s, c = math.sin(decision.lean_rad), math.cos(decision.lean_rad)
    return (s * dx / norm, s * dy / norm, -c)


def primary_heading(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """Another heading for the auger: level, pushing away from the truck, the untried first."""
    origin = _worked_plan(attempts, "primary")
    if origin is None or origin.decision is None or origin.decision.domain is None:
        return None
    if _refused(attempts):
        return None
    tried = _headings_tried(attempts)
    for heading in _away_headings(origin.decision.domain, view.truck_xy_m):
        if heading not in tried:
            return _retarget(
                origin.decision, FALLBACK + "primary_heading",
                f"the auger could not work the {origin.decision.region} heading "
                f"{origin.decision.heading} ({_short(attempts[-1].failure)}): work it heading "
                f"{heading}, away from the truck",
                heading, undone=origin.undone)
    return None



def _untried_origin(attempts: Sequence[Attempt], activity: str, rule: str) -> Attempt | None:
    """The plan a one-time alternative rewrites, or None once `rule` has been tried."""
    return None if _tried(attempts, rule) else _worked_plan(attempts, activity)

def primary_to_secondary(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """The region the auger could not work, handed to the air knife (slower, but it may plunge)."""
    origin = _untried_origin(attempts, "primary", FALLBACK + "primary_to_secondary")
    if origin is None or origin.decision is None:
        return None
    return _retarget(
        origin.decision, FALLBACK + "primary_to_secondary",
        f"the auger could not work the {origin.decision.region} "
        f"({_short(attempts[-1].failure)}): the air knife works it instead",
        "down", activity="secondary", undone=origin.undone)


def secondary_heading(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """Another heading for the air knife: from above when it advanced a face, else level."""
    origin = _worked_plan(attempts, "secondary")
    if origin is None or origin.decision is None or origin.decision.domain is None:
        return None
    tried = _headings_tried(attempts)
    first = origin.decision.heading
    candidates: list[Heading] = ["down"] if first != "down" else []
    candidates += _away_headings(origin.decision.domain, view.truck_xy_m)
    for heading in candidates:
        if heading not in tried:
            return _retarget(
                origin.decision, FALLBACK + "secondary_heading",
                f"the air knife could not work the {origin.decision.region} heading {first} "
                f"({_short(attempts[-1].failure)}): work it heading {heading}",
                heading, undone=origin.undone)
    return None


def secondary_lance(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """The plunged lance: the face worked in slices from above, one lance length at a time.

    A horizontal lance needs its length of free space behind the nozzle; plunged, it needs only
    the slice above. The element's depth is halved, so the lance dips less per slice.
    """
    origin = _untried_origin(attempts, "secondary", FALLBACK + "secondary_lance")
    if origin is None or origin.decision is None:
        return None
    return _retarget(
        origin.decision, FALLBACK + "secondary_lance",
        f"no heading works the {origin.decision.region} "
        f"({_short(attempts[-1].failure)}): plunge the lance, in thin slices from above",
        "down", undone=origin.undone)


def secondary_trench(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """An air-knife trench from above along a length of the target no domain reached."""
    origin = _origin(attempts)
    if origin is None or origin.activity != "secondary":
        return None
    planner, model = view.planner, view.model
    frame = planner.frame(model)
    if frame is None:
        return None
    target = frame.target.intersection(model.site) or frame.target
    spans = [frame.along_range(d.region) for d in model.completed("secondary")
             if d.rule != SLIT_RULE]  # the slit stops above the target
    failed = [d.domain for d in view.offered if d.rule == FALLBACK + "secondary_trench"]
    beyond = planner.rules.secondary.beyond_target_m
    across = (max(target.lo[frame.across] - beyond, model.site.lo[frame.across]),
              min(target.hi[frame.across] + beyond, model.site.hi[frame.across]))
    z = (max(model.site.lo[2], frame.target.lo[2] - planner.rules.corners.below_target_m),
         model.floor_z_m())
    for span in uncovered_spans(spans, frame.along_range(target)):
        box = frame.box(span, across, z)
        if box in failed:
            continue
        return Decision(
            "secondary", f"trench {_inches(span[0])}-{_inches(span[1])}",
            FALLBACK + "secondary_trench",
            f"{_short(origin.failure)}: trench the target with the air knife from above "
            f"between {_inches(span[0])} and {_inches(span[1])} along {frame.along_name}",
            box, "down")
    return None


def scan_closer(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """The scan again with the array closer to the soil: every sensor reaches deeper."""
    origin = _origin(attempts)
    if origin is None or origin.activity != "scan" or view.standoff_m <= SCAN_CLOSE_STANDOFF_M:
        return None
    site, floor = view.model.site, view.model.floor_z_m()
    domain = Cuboid(site.lo, (site.hi[0], site.hi[1], floor))
    if any(d.rule == FALLBACK + "scan_closer" and d.domain == domain for d in view.offered):
        return None  # one closer scan from each floor
    gain = view.standoff_m - SCAN_CLOSE_STANDOFF_M
    region = "top surface" if floor >= site.hi[2] else "top slice floor"
    return Decision(
        "scan", f"{region}, closer", FALLBACK + "scan_closer",
        f"{_short(origin.failure)}: scan again with the array {_inches(SCAN_CLOSE_STANDOFF_M)} "
        f"over the soil, {_inches(gain)} closer, so every sensor sees deeper",
        domain, "down")


def _pothole(view: FallbackView, wide: bool) -> Decision | None:
    """An air-knife slit across the target's drawn line, to uncover what crosses it there."""
    model, planner = view.model, view.planner
    record, drawn = model.record, model.drawn
    if not planner.rules.identity.search or record is None or drawn is None or (
            record.axis not in (0, 1)):
        return None
    along = record.axis
    across = 1 - along
    site = model.site
    band = planner.rules.identity.search_band_m + drawn.uncertainty_m
    line = (drawn.bounds.lo[across], drawn.bounds.hi[across])
    if model.locate is not None and model.locate.axis == along:  # the locator's line first
        half = LOCATE_SIGMAS * model.locate.sigma_across_m
        line = (model.locate.across_m - half, model.locate.across_m + half)
        band = planner.rules.identity.search_band_m / 2
    if wide:
        span = (site.lo[across], site.hi[across])
    else:
        span = (max(line[0] - band, site.lo[across]), min(line[1] + band, site.hi[across]))
    width = planner.tools.secondary[along]
    middle = min(max(view.truck_xy_m[along], site.lo[along] + width),
                 site.hi[along] - width)  # the stretch nearest the truck, inside the site
    lo, hi = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    lo[along], hi[along] = middle - width / 2, middle + width / 2
    lo[across], hi[across] = span
    lo[2] = max(site.lo[2], drawn.bounds.lo[2] - band)
    hi[2] = model.floor_z_m()
    if hi[2] - lo[2] <= 0.0:
        return None
    box = Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))
    if any(d.domain == box for d in view.offered):
        return None
    kind = "scan_pothole_wide" if wide else "scan_pothole"
    where = ("across the whole site" if wide
             else f"{_inches(band)} each side of where the map draws {record.name}")
    return Decision(
        "secondary", "pothole" + (", wider" if wide else ""), FALLBACK + kind,
        f"{record.name} ({record.describe()}) is not where it was believed: the air knife cuts "
        f"a trial slit across its line, {where}, down to {_inches(site.hi[2] - lo[2])} deep; "
        "whatever crosses the slit is uncovered and looked at",
        box, "down")


def scan_pothole(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """Potholing: a trial slit across the drawn line's uncertainty band (issue 28)."""
    origin = _origin(attempts)
    if origin is None or origin.activity != "scan":
        return None
    return _pothole(view, wide=False)


def scan_pothole_wide(attempts: Sequence[Attempt], view: FallbackView) -> Decision | None:
    """Potholing again, across the whole site's width: the map may be off by more."""
    origin = _origin(attempts)
    if origin is None or origin.activity != "scan":
        return None
    return _pothole(view, wide=True)


ALTERNATIVES: dict[str, tuple[str, ...]] = {  # each activity's alternatives, in the order tried
    "scan": ("scan_closer", "scan_pothole", "scan_pothole_wide"),
    "primary": ("primary_lean", "primary_heading", "primary_to_secondary"),
    "secondary": ("secondary_heading", "secondary_lance", "secondary_trench"),
}
KNOWLEDGE: dict[str, Alternative] = {
    "primary_lean": primary_lean,
    "primary_heading": primary_heading,
    "primary_to_secondary": primary_to_secondary,
    "secondary_heading": secondary_heading,
    "secondary_lance": secondary_lance,
    "secondary_trench": secondary_trench,
    "scan_closer": scan_closer,
    "scan_pothole": scan_pothole,
    "scan_pothole_wide": scan_pothole_wide,
}
# how often each alternative may be retried (the rest offer one)
MAX_TRIES = {"primary_lean": len(LEANS_RAD), "primary_heading": 2, "secondary_heading": 3}


def domain_owner(activity: ActivityName, decision: Decision) -> ActivityName:
    """Whose domain an alternative's work is: a scan's potholes are dug space, not a scan's."""
    if activity == "scan" and decision.activity in ("primary", "secondary"):
        return decision.activity
    return activity


def standoff_of(decision: Decision, usual_m: float) -> float:
    """The scanner's stand-off for a scan decision [m]: closer for the closer alternative."""
    return SCAN_CLOSE_STANDOFF_M if decision.rule == FALLBACK + "scan_closer" else usual_m


def element_depth_factor(decision: Decision) -> float:
    """How much of the tool's element depth a decision's passes use (the plunged lance: half)."""
    return 0.5 if decision.rule == FALLBACK + "secondary_lance" else 1.0


def give_up_reason(attempts: Sequence[Attempt], default: str) -> str:
    """Why the run ends: the first failure, then what the alternatives met."""
    chain = episode(attempts)
    if not chain:
        return default
    first, rest = chain[0], chain[1:]
    if not rest:
        return first.failure
    tried = "; ".join(f"{a.rule.removeprefix(FALLBACK)}: {_short(a.failure)}" for a in rest)
    return f"{first.failure}; alternatives tried: {tried}"


def _short(text: str, limit: int = 120) -> str:
    """A failure's first clause (the machine's detail after the colon is for the log)."""
    if len(text) <= limit:
        return text
    head = text.split(": ", 1)[0]
    return head if " cannot work " in head else text[:limit].rstrip() + "..."


def _inches(length_m: float) -> str:
    return f"{m_to_in(length_m):.0f} in"
