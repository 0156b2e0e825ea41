"""Verifying an exposure (issue 28): rival candidates, a close look at one, the shell's clear-up.

A rival is another line that could be the target as well as the one believed: parallel to the
record, of its section and class, within the rulebook's map search radius of the drawn line. The
believed target's place must beat them all by the rulebook's confidence: each place is weighed
by how well it fits the drawn line (its stated accuracy, with a chance the record is off by far
more: `identity.Place`), or the locator's reading where the site has one, which also rules out
every line off it. A rival seen up close that wins by that confidence becomes the target; one
that neither wins nor loses makes the run `ambiguous`. With sensors that may miss, the drawn
place itself is a candidate (`UNSEEN_CHANCE` of its density) until it is dug or looked at. A rival
seen up close that matches makes the run `ambiguous`; one only scanned is looked at first, by an
air-knife slit across it (`look_at`), whose close view rules it in or out.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import m_to_in
from rex_bt.world_model.identity import long_axis
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import AS_MAPPED, KnownObject

BEYOND_BELIEVED = 2.5  # rivals are looked for this many times as far off as the believed line
UNSEEN_CHANCE = 0.3  # that sensors which may miss missed the target where the map draws it
AS_DRAWN = " (where drawn)"  # the name of the drawn place when it is a candidate of its own
SCANNED_SECTION_SLACK_M = 0.0127  # a scanned section may be off its claimed bound by this [m]
LOOK_BELOW_M = 0.0254  # a close look reaches this far below the line's believed bottom [m]


def _same_line(a: Cuboid, b: Cuboid, axis: int) -> bool:
    """Whether `a`'s centre lies inside `b`'s section: two records of one line."""
    return all(abs(a.center[i] - b.center[i]) <= b.size[i] / 2 for i in range(3) if i != axis)


def _off_line_m(a: Cuboid, b: Cuboid, axis: int) -> float:
    """How far apart two parallel lines lie, across their axis and in depth [m]."""
    return max(abs(a.center[i] - b.center[i]) for i in range(3) if i != axis)


@dataclass(frozen=True)
class Rivals:
    """Lines of the target's kind that could be it, weighed by place against the believed one."""

    own: float  # the believed target's place density
    seen: tuple[tuple[float, str], ...] = ()  # seen up close and matching: (density, name)
    scanned: tuple[tuple[float, KnownObject], ...] = ()  # only scanned, likeliest first

    @property
    def total(self) -> float:
        """The densities of every candidate, the believed target's included."""
        return self.own + sum(f for f, _ in self.seen) + sum(f for f, _ in self.scanned)

    def likelier(self, confidence: float) -> str | None:
        """A rival seen up close that is the target with this confidence, by its place."""
        best = max(self.seen, default=None)
        return best[1] if best is not None and best[0] >= confidence * self.total else None

    def doubt(self, confidence: float) -> bool:
        """Whether the believed target's place leaves it less sure than `confidence`."""
        return self.own < confidence * self.total


def rivals(model: WorldModel, search_m: float, may_miss: bool = False,
           looked: tuple[str, ...] = ()) -> Rivals:
    """The lines that could be the target besides the believed one (see the module's doc).

    A scanned candidate already `looked` at is none any more: the look saw it, or saw nothing.
    """
    target, record, drawn, place = model.target, model.record, model.drawn, model.place()
    if target is None or record is None or drawn is None or place is None:
        return Rivals(1.0)
    axis = place.axis
    located = model.locate is not None
    # as far off as the rules search, and farther when the believed target is off by more
    reach = max(search_m,
                BEYOND_BELIEVED * _off_line_m(target.bounds, drawn.bounds, axis)
                ) + drawn.uncertainty_m
    seen: list[tuple[float, str]] = []
    scanned: list[tuple[float, KnownObject]] = []
    for obj in model.obstructions():
        if obj.name in model.mapped or obj.name.endswith(AS_MAPPED) or obj.status == "suspected":
            continue
        if _off_line_m(obj.bounds, drawn.bounds, axis) > reach:
            continue
        if located and not model.on_locate(obj.bounds, obj.uncertainty_m):
            continue  # the locator's signal is not on it: another line
        if _same_line(obj.bounds, target.bounds, axis):
            continue  # a second record of the believed target itself
        fit = place.density(obj.bounds, obj.uncertainty_m)
        if obj.seen is not None:
            if obj.seen.axis == axis and model.seen_as_target(obj.seen):
                seen.append((fit, obj.name))  # its kind matches; its place is weighed
        elif long_axis(obj.bounds) in (axis, None) and _could_be(
                obj, record.section_m, axis, record.material in ("steel", "cast_iron")):
            scanned.append((fit, obj))  # a line, or a stretch of one, the scans saw
    seen_there = any(o.seen is not None and o.bounds.overlaps(drawn.envelope)
                     for o in model.objects.values())  # a close view already looked there
    if may_miss and not seen_there and not drawn.envelope.overlaps(target.envelope) and not any(
            drawn.bounds.intersection(model.site) is not None
            and region.contains(drawn.bounds.intersection(model.site))  # type: ignore[arg-type]
            for region in model.working_regions()):
        # the target may lie where the map draws it, unseen by sensors that miss: a candidate
        unseen = replace(drawn, name=f"{drawn.name}{AS_DRAWN}", role="obstruction")
        scanned.append((UNSEEN_CHANCE * place.density(drawn.bounds, drawn.uncertainty_m),
                        unseen))
    scanned = [(f, o) for f, o in scanned if o.name not in looked]
    scanned.sort(key=lambda pair: -pair[0])
    return Rivals(place.density(target.bounds, target.uncertainty_m), tuple(seen),
                  tuple(scanned))


def _could_be(obj: KnownObject, section_m: tuple[float, float], axis: int,
              ferrous: bool) -> bool:
    """Whether a scanned line's section and magnetic answer allow it to be the record's."""
    if obj.ferrous is not None and obj.ferrous != ferrous:
        return False
    across = 1 - axis if axis < 2 else 0
    got = (obj.bounds.size[across], obj.bounds.size[2])
    slack = 2.0 * obj.uncertainty_m + SCANNED_SECTION_SLACK_M
    return all(abs(g - w) <= slack for g, w in zip(got, section_m, strict=True))


def look_at(model: WorldModel, rival: KnownObject, frame: TargetFrame,
            slit_m: float) -> Decision:
    """An air-knife slit across a scanned rival, `slit_m` long, to see it up close."""
    site = model.site
    env = rival.envelope
    lo_a, hi_a = frame.along_range(rival.bounds.intersection(site) or rival.bounds)
    middle = (lo_a + hi_a) / 2
    across = (max(env.lo[frame.across], site.lo[frame.across]),
              min(env.hi[frame.across], site.hi[frame.across]))
    z = (max(site.lo[2], rival.bounds.lo[2] - LOOK_BELOW_M), model.floor_z_m())
    box = frame.box((middle - slit_m / 2, middle + slit_m / 2), across, z)
    return Decision(
        "secondary", f"close look at {rival.name}", "identity::look",
        f"{rival.name}, a line like the target's record, lies within the map's reach of where "
        f"the target is drawn, {m_to_in(_off_line_m(rival.bounds, frame.target, frame.along)):.0f}"
        " in from the line believed: the air knife uncovers it across, to see which is which",
        box, "down")
