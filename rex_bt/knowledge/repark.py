"""Re-parking the truck as the last fallback (issue 24): what to work again from a new place.

When every alternative of an episode failed and the run would end `unreachable`, a movable
truck may park elsewhere in its region. The plans to try from there are the episode's own: the
plan the rules made first, then each alternative it tried, each over what the first left undone.
Whether one of them works from a place is the machine's to say (`robot.parking`, then planning).
"""

from __future__ import annotations

from collections.abc import Sequence

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.fallbacks import Attempt, episode
from rex_bt.vocabulary import ActivityName
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import format_ft_in

REPARK_RULE = "fallback::repark"
MAX_MOVES = 3  # moves in one run: a site that needs more wants another plan, not more driving


def repark_origin(attempts: Sequence[Attempt], activity: ActivityName) -> Attempt | None:
    """The episode's first plan of `activity` with a domain, when the run would end unreachable.

    The episode may begin with an evaluation's verdict (no plan, e.g. a length no rule can
    clear); its first alternative with a domain is then the plan to work from elsewhere.
    """
    chain = episode(attempts)
    if not chain or chain[0].outcome != "unreachable":
        return None
    return next((a for a in chain if a.activity == activity and a.decision is not None
                 and a.decision.domain is not None), None)


def repark_plans(attempts: Sequence[Attempt], activity: ActivityName) -> list[Decision]:
    """The episode's plans of `activity` to try from a new place, each over the undone rest."""
    origin = repark_origin(attempts, activity)
    if origin is None or origin.decision is None or origin.decision.domain is None:
        return []
    undone = origin.undone
    region = origin.decision.domain
    if undone:
        region = _hull(undone).intersection(region) or region
    out: list[Decision] = []
    seen: set[tuple[str, str, float]] = set()
    for attempt in episode(attempts):
        d = attempt.decision
        if d is None or d.domain is None or d.activity != activity:
            continue
        key = (d.rule, d.heading, d.lean_rad)
        if key in seen:
            continue
        seen.add(key)
        out.append(Decision(d.activity, d.region, d.rule, d.reason,
                            d.domain.intersection(region) or region, d.heading,
                            d.working_domain, d.lean_rad))
    return out


def repark_reason(tool_label: str, failure: str, to_xy_m: tuple[float, float],
                  yaw_deg: float, drive_m: float, move_s: float) -> str:
    """The listing's sentence for one move: why, and where to."""
    why = failure.split(": ", 1)[0]
    x, y = to_xy_m
    return (f"{why}, from where the truck is; the reach map and a plan show the {tool_label} "
            f"works it from x {format_ft_in(x)}, y {format_ft_in(y)} facing {yaw_deg:.0f} deg "
            f"({drive_m:.1f} m away): stow the arm, move the truck ({move_s / 60:.0f} min), "
            "re-register the site from there and go on")


def _hull(boxes: tuple[Cuboid, ...]) -> Cuboid:
    lo = tuple(min(b.lo[k] for b in boxes) for k in range(3))
    hi = tuple(max(b.hi[k] for b in boxes) for k in range(3))
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))
