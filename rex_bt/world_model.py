"""What the supervisor believes: known objects, the target's identity, working/operating domains.

It starts from the preplan only (utility-map objects, inflated by their uncertainty) and learns the
rest from the ground's reports. It never reads the truth. Paper section 3.2.1.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from typing import Literal

from rex_bt.interface import Detection, Heading, Locate, Observation
from rex_bt.knowledge.identity import (
    LOOKALIKE,
    PIPE_ASPECT,
    Place,
    TargetRecord,
    describe_view,
    match,
)
from rex_bt.knowledge.identity import long_axis as _long_axis
from rex_bt.knowledge.risk import Look
from rex_bt.knowledge.vocabulary import ActivityName
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario_types import FERROUS_MATERIALS, SiteSpec

ObjectStatus = Literal["suspected", "detected", "exposed"]
DomainStatus = Literal["inactive", "active", "completed"]
STATUS_RANK = {"suspected": 0, "detected": 1, "exposed": 2}
LOCATE_SIGMAS = 3.0  # a line this many of the locator's sigmas off its reading is another line
MIN_REACH_M = 0.6096  # a record may be off by this much at least, whatever the rules search [m]
AS_MAPPED = " (as mapped)"  # suffix of a record's mapped position kept after a scan moved it


@dataclass(frozen=True)
class KnownObject:
    """An object as the supervisor believes it: best bounds, per-face uncertainty [m], status."""

    name: str
    role: Literal["target", "obstruction"]
    bounds: Cuboid
    uncertainty_m: float
    status: ObjectStatus
    source: str  # "map", a sensor kind, or "exposure"
    ferrous: bool | None = None
    seen: Observation | None = None  # the latest close view of it, once a tool uncovered it

    @property
    def envelope(self) -> Cuboid:
        """Where the object may be: bounds inflated by the uncertainty."""
        return self.bounds.inflated(self.uncertainty_m)

    def summary(self) -> dict[str, object]:
        """JSON-able description for events."""
        return {
            "name": self.name,
            "role": self.role,
            "status": self.status,
            "bounds": self.bounds.as_dict(),
            "uncertainty_m": round(self.uncertainty_m, 5),
        }


@dataclass(frozen=True)
class Domain:
    """A working (excavated) or operating (being worked) volume, named as the paper names them."""

    name: str  # e.g. "top slice", "origin corner"
    activity: ActivityName
    region: Cuboid
    heading: Heading
    status: DomainStatus
    rule: str


@dataclass(frozen=True)
class ModelChange:
    """One change to the world model, for the event stream."""

    change: str
    name: str
    detail: dict[str, object]


@dataclass(frozen=True)
class Rejected:
    """An uncovered object that is not the target: its name, the view and why not."""

    name: str
    seen: Observation
    confidence: float
    why: str


class WorldModel:
    """The supervisor's database of the site (one instance per run, updated by evaluate leaves)."""

    # Commands a plan completed before it failed: excavated, though its domain never completes
    # (an alternative takes over only what it left). A class default for models saved before it.
    worked: tuple[Cuboid, ...] = ()
    # issue 28: the work order's record of the target, and what the close views said
    record: TargetRecord | None = None
    min_confidence: float = 0.9
    target_confidence: float = 0.0  # of the close view that made the target's identity
    rejected: tuple[Rejected, ...] = ()
    target_epoch: int = 0  # counts the times the target's believed place was given up
    drawn: KnownObject | None = None  # the target as the map drew it (a wider belief's seed)
    mapped: frozenset[str] = frozenset()  # the utility map's records, by name
    records: dict[str, TargetRecord] = {}  # noqa: RUF012 (read only) what the map says of each
    drawn_at: dict[str, tuple[Cuboid, float]] = {}  # noqa: RUF012 (read only) and where, how surely
    locate: Locate | None = None  # the locator's reading of the target line, when there is one
    search_reach_m: float = 0.0  # how far off the map the target's close view may be found [m]
    looks: tuple[Look, ...] = ()  # the scans made, as made (issue 29: what they may have missed)

    def __init__(self, site: Cuboid, target_name: str, map_search_m: float = 0.0) -> None:
        self.site = site
        # How far from a mapped record a scan may find it displaced (0: only where the map says)
        self.map_search_m = map_search_m
        self.objects: dict[str, KnownObject] = {}
        self.target_name = target_name  # the map's name for the target
        self.target_identified = False
        self.domains: list[Domain] = []
        self.operating: Domain | None = None
        self._found = 0

    @classmethod
    def from_preplan(cls, spec: SiteSpec, map_search_m: float = 0.0,
                     min_confidence: float = 0.9, search_reach_m: float = 0.0) -> WorldModel:
        """The preplan: the utility map's records only, suspected, with the map's uncertainty."""
        model = cls(spec.site.bounds, spec.target_name, map_search_m)
        model.min_confidence = min_confidence
        model.search_reach_m = search_reach_m
        model.mapped = frozenset(rec.name for rec in spec.utility_map.records)
        model.records = {rec.name: TargetRecord.of(rec) for rec in spec.utility_map.records}
        model.drawn_at = {rec.name: (rec.bounds, rec.uncertainty_m)
                          for rec in spec.utility_map.records}
        for rec in spec.utility_map.records:
            model.objects[rec.name] = KnownObject(
                rec.name, rec.role, rec.bounds, rec.uncertainty_m, "suspected", "map",
                rec.material in FERROUS_MATERIALS,
            )
            if rec.name == spec.target_name:
                model.record = TargetRecord.of(rec)
                model.drawn = model.objects[rec.name]
        return model

    def place(self) -> Place | None:
        """Where the target should be, to weigh a line's place against rivals (None: no record)."""
        if self.record is None or self.drawn is None or self.record.axis not in (0, 1):
            return None
        return Place(self.drawn.bounds, self.drawn.uncertainty_m, self.record.axis,
                     max(self.search_reach_m, MIN_REACH_M) + self.drawn.uncertainty_m,
                     self.site, self.locate)

    def target_match(self, seen: Observation) -> float:
        """How surely a close view is the target (1.0 when the model has no record)."""
        return match(self.record, seen).confidence if self.record is not None else 1.0

    def take_locates(self, locates: Iterable[Locate]) -> None:
        """Keep the locator's latest reading of the target line (the closest is the best)."""
        for reading in locates:
            if self.locate is None or reading.sigma_across_m <= self.locate.sigma_across_m:
                self.locate = reading

    def locate_sigmas(self, box: Cuboid, uncertainty_m: float = 0.0) -> float:
        """How many of the locator's sigmas a line in `box` lies from its reading (0: none)."""
        reading = self.locate
        if reading is None:
            return 0.0
        centre = box.center
        across = 1 - reading.axis
        da = abs(centre[across] - reading.across_m) / math.hypot(reading.sigma_across_m,
                                                                  uncertainty_m)
        dz = abs(centre[2] - reading.z_m) / math.hypot(reading.sigma_z_m, uncertainty_m)
        return max(da, dz)

    def on_locate(self, box: Cuboid, uncertainty_m: float = 0.0) -> bool:
        """Whether a line in `box` could be the one the locator reads (always, without one)."""
        return self.locate_sigmas(box, uncertainty_m) <= LOCATE_SIGMAS

    def seen_as_target(self, seen: Observation | None) -> bool:
        """True when a close view is the target's above the rulebook's confidence."""
        return seen is not None and self.target_match(seen) >= self.min_confidence

    # -- queries ---------------------------------------------------------------------------
    @property
    def target(self) -> KnownObject | None:
        """The target once a sensor or a tool has confirmed it; None before."""
        if not self.target_identified:
            return None
        return self.objects.get(self.target_name)

    @property
    def suspected_target(self) -> KnownObject | None:
        """The target as the map gives it, confirmed or not."""
        return self.objects.get(self.target_name)

    def obstructions(self) -> list[KnownObject]:
        """Every known non-target object, by name."""
        return [o for n, o in sorted(self.objects.items()) if n != self.target_name]

    def completed(self, activity: str | None = None) -> list[Domain]:
        """Completed working domains, in completion order."""
        return [
            d for d in self.domains
            if d.status == "completed" and (activity is None or d.activity == activity)
        ]

    def has_completed(self, name: str) -> bool:
        """True when a domain of this name is completed."""
        return any(d.name == name and d.status == "completed" for d in self.domains)

    def working_regions(self) -> list[Cuboid]:
        """Excavated space the tools may move in.

        The completed excavation domains, then the commands of plans that failed part-way
        (`keep_worked`).
        """
        return [*(d.region for d in self.completed() if d.activity != "scan"), *self.worked]

    def floor_z_m(self) -> float:
        """Bottom of the completed top slice, or the surface."""
        top = [d for d in self.completed() if d.name == "top slice"]
        return top[0].region.lo[2] if top else self.site.hi[2]

    # -- updates ---------------------------------------------------------------------------
    def activate(self, domain: Domain) -> ModelChange:
        """Make `domain` the current operating domain."""
        self.operating = replace(domain, status="active")
        return ModelChange("domain_active", domain.name, {"domain": domain.region.as_dict()})

    def keep_worked(self, name: str, volumes: Sequence[Cuboid]) -> list[ModelChange]:
        """Volumes of domain `name` its failed plan excavated: free space from now on.

        Without them, an alternative that works only what the plan left (`fallbacks`) would
        complete a domain that leaves them out, and the tools would take them for soil.
        """
        new = [v for v in volumes if v not in self.worked]
        self.worked = (*self.worked, *new)
        return [ModelChange("worked_kept", name, {"domain": v.as_dict()}) for v in new]

    def complete_operating(self) -> ModelChange | None:
        """The operating domain becomes a completed working domain (paper 2.2)."""
        if self.operating is None:
            return None
        done = replace(self.operating, status="completed")
        self.domains.append(done)
        self.operating = None
        return ModelChange("domain_completed", done.name, {"domain": done.region.as_dict()})

    def integrate(
        self, detections: Iterable[Detection], exposed: bool = False
    ) -> list[ModelChange]:
        """Merge sensed or uncovered objects: match known ones, add new ones, confirm the target."""
        changes: list[ModelChange] = []
        ordered = sorted(detections, key=lambda d: (d.bounds.lo, d.bounds.hi, d.source))
        matches = self._assign(ordered)
        for k, det in enumerate(ordered):
            match = matches.get(k)
            if match is None and det.observed is not None:
                changes += self._not_the_target(det)
            if match is None:
                self._found += 1
                name = f"found_{self._found}"
                obj = KnownObject(
                    name, "obstruction", det.bounds, det.uncertainty_m,
                    "exposed" if exposed else "detected", det.source, det.ferrous,
                    det.observed,
                )
                self.objects[name] = obj
                changes.append(ModelChange("object_added", name, obj.summary()))
                self._reject(name, det)
                continue
            if displaced_from_map(match, det, self.map_search_m, self.site):
                changes += self._keep_mapped_position(match, det)
            updated = self._update(match, det, exposed)
            if det.observed is not None:
                updated = replace(updated, seen=_merged(match.seen, det.observed))
                if match.name == self.target_name:
                    self.target_confidence = self.target_match(det.observed)
                else:
                    self._reject(match.name, det)
            self.objects[match.name] = updated
            if replace(updated, seen=match.seen) != match:  # a new close view alone is no event
                changes.append(ModelChange("object_updated", match.name, updated.summary()))
            if match.name == self.target_name and not self.target_identified:
                self.target_identified = True
                if self.target_epoch > 0:  # found again after a doubt: the plans start afresh
                    self.target_epoch += 1
                changes.append(ModelChange("target_identified", match.name, updated.summary()))
        return changes

    def _assign(self, detections: list[Detection]) -> dict[int, KnownObject]:
        """Which known object each detection of one report is of: one-to-one, best overlap first.

        A report's detections are of distinct objects (the sensors fuse per object), so two of
        them never update one known object. A pair is a candidate only when one side's bounds lie
        within the other's uncertainty envelope: two uncertain neighbours do not merge just
        because their envelopes touch. The best overlap is the largest share of the two boxes'
        union (not of volume: a big uncertain record must not take a small one's detection).
        """
        pairs: list[tuple[float, int, str]] = []
        for k, det in enumerate(detections):
            probe = det.bounds.inflated(det.uncertainty_m)
            for name, obj in sorted(self.objects.items()):
                if name == self.target_name and not self.on_locate(det.bounds,
                                                                   det.uncertainty_m):
                    continue  # the locator's signal is not on it: another line
                if det.observed is not None and not self._may_be(det.observed, name, obj,
                                                                 det.bounds):
                    continue  # a close view that contradicts what is known of it
                common = _overlap_match(det, obj)
                if common is None and self._far_view_of_target(det, name):
                    pairs.append((-2.0, k, name))  # the record's line, found off the map
                    continue
                if common is not None and _like(det, obj):  # no blob is taken for a pipe
                    probe_m3, envelope_m3 = probe.volume, obj.envelope.volume
                    share = common.volume / max(probe_m3 + envelope_m3 - common.volume, 1e-12)
                    if name == self.target_name and det.observed is not None:
                        share = 2.0  # a view that matches the record is the target's first
                    pairs.append((-share, k, name))
                elif _collinear(probe, obj):  # the next stretch of a known pipe
                    pairs.append((0.0, k, name))
                elif displaced_from_map(obj, det, self.map_search_m, self.site):  # the map was off
                    pairs.append((1.0 + _axis_gap_m(det.bounds, obj.bounds), k, name))
        out: dict[int, KnownObject] = {}
        taken: set[str] = set()
        for _, k, name in sorted(pairs):
            if k not in out and name not in taken:
                out[k] = self.objects[name]
                taken.add(name)
        return out

    def _far_view_of_target(self, det: Detection, name: str) -> bool:
        """Whether a close view may be the target's far from its belief.

        Within the search reach of the drawn line; anywhere with a locator (`_may_be` then holds
        it to the locator's reading).
        """
        if name != self.target_name or det.observed is None or self.drawn is None:
            return False
        target = self.objects.get(name)
        if target is not None and self.seen_as_target(target.seen):
            return False  # confirmed where it is: a like view elsewhere is another line
        reach = self.search_reach_m if self.locate is None else 2.0 * max(self.site.size)
        wide = replace(self.drawn, uncertainty_m=self.drawn.uncertainty_m + reach)
        return _overlap_match(det, wide) is not None

    def _may_be(self, seen: Observation, name: str, obj: KnownObject, det_bounds: Cuboid,
                ) -> bool:
        """Whether a close view may be of known object `obj` (issue 28).

        Not the target's unless it matches the record; not of an object seen up close
        before unless the two views agree.
        """
        if name == self.target_name and self.record is not None:
            return (self.seen_as_target(seen) and self.on_locate(det_bounds)
                    and self._likeliest_record(seen, det_bounds) == self.target_name)
        if name == self.target_name + AS_MAPPED and self.seen_as_target(seen):
            return False  # the target's view, not the mapped place's ghost
        record = self.records.get(name.removesuffix(AS_MAPPED))
        if obj.seen is None and record is not None:  # not what the map says is there
            return match(record, seen).confidence >= self.min_confidence
        return obj.seen is None or _views_agree(obj.seen, seen)

    def _likeliest_record(self, seen: Observation, box: Cuboid) -> str | None:
        """The map record a close view of a line in `box` is likeliest of, by kind and place.

        Each record whose kind the view matches is weighed by the view's likelihood ratio and
        how well `box` fits where that record is drawn (`identity.Place`): a clay tile drain
        drawn 8 in off explains a clay tile line better than a plastic main drawn 3 ft off.
        """
        best: tuple[float, str] | None = None
        for name, record in sorted(self.records.items()):
            kind = match(record, seen).confidence
            if kind < self.min_confidence or record.axis not in (0, 1) or name not in self.drawn_at:
                continue
            drawn, sigma = self.drawn_at[name]
            place = Place(drawn, sigma, record.axis, max(self.search_reach_m, MIN_REACH_M) + sigma,
                          self.site, self.locate if name == self.target_name else None)
            score = (math.log(kind / max(1.0 - kind, 1e-300))
                     + math.log(max(place.density(box), 1e-300)))
            if best is None or score > best[0]:
                best = (score, name)
        return best[1] if best is not None else self.target_name

    def _reject(self, name: str, det: Detection) -> None:
        """Remember a close view of something that is not the target, and why not."""
        if det.observed is None or self.record is None or any(
                r.name == name for r in self.rejected):
            return
        verdict = match(self.record, det.observed)
        if verdict.confidence < self.min_confidence:
            self.rejected = (*self.rejected, Rejected(name, det.observed, verdict.confidence,
                                                      verdict.why))

    def _not_the_target(self, det: Detection) -> list[ModelChange]:
        """An uncovered object where the target was believed, that is not it: widen the belief.

        The target goes back to where the map drew it, unconfirmed, its uncertainty grown to
        reach the place it was wrongly believed at; the planner plans afresh (`target_epoch`).
        """
        target = self.objects.get(self.target_name)
        assert det.observed is not None
        if target is None or self.record is None or self.seen_as_target(target.seen):
            return []
        probe = det.bounds.inflated(det.uncertainty_m)
        parallel = det.observed.axis == self.record.axis
        if not (probe.overlaps(target.bounds) or (parallel and probe.overlaps(target.envelope))):
            return []  # a crossing line only grazing where the target may be doubts nothing
        return self.doubt_target(describe_view(det.observed), target.bounds)

    def doubt_target(self, seen: str, believed: Cuboid) -> list[ModelChange]:
        """Give up the target's believed place: back where the map drew it, widened to reach it.

        The planner plans afresh (`target_epoch`).
        """
        target = self.objects[self.target_name]
        drawn = self.drawn or target
        reach = max(abs(a - b) for a, b in zip(drawn.bounds.center, believed.center,
                                                 strict=True))
        widened = replace(drawn, uncertainty_m=max(drawn.uncertainty_m, reach + 0.05),
                          status="suspected", source="map", seen=None)
        reading = self.locate
        if reading is not None and reading.axis == _long_axis(drawn.bounds):
            # the locator's line is where to look: the drawn section, moved onto its reading
            across = 1 - reading.axis
            shift = [0.0, 0.0, 0.0]
            shift[across] = reading.across_m - drawn.bounds.center[across]
            shift[2] = reading.z_m - drawn.bounds.center[2]
            widened = replace(widened, bounds=drawn.bounds.translated(
                (shift[0], shift[1], shift[2])), uncertainty_m=LOCATE_SIGMAS * max(
                    reading.sigma_across_m, reading.sigma_z_m), source="locator")
        self.objects[self.target_name] = widened
        self.target_identified = False
        self.target_epoch += 1
        self.target_confidence = 0.0
        return [ModelChange("target_doubted", self.target_name, {**widened.summary(),
                                                                 "seen": seen})]

    def retarget(self, name: str) -> list[ModelChange]:
        """The line `name`, seen up close and likelier by its place, is the target after all.

        The line believed until now becomes an obstruction under a name of its own; the
        planner plans afresh (`target_epoch`).
        """
        old, new = self.objects[self.target_name], self.objects.pop(name)
        self._found += 1
        moved = f"found_{self._found}"
        self.objects[moved] = replace(old, name=moved, role="obstruction")
        bounds = new.bounds
        if self.drawn is not None and _long_axis(self.drawn.bounds) is not None:
            bounds = _hull_along_long_axis(new.bounds, self.drawn.bounds)  # the line runs on
        self.objects[self.target_name] = replace(new, name=self.target_name, role="target",
                                                 bounds=bounds)
        self.target_identified = True
        self.target_epoch += 1
        return [ModelChange("object_added", moved, self.objects[moved].summary()),
                ModelChange("target_moved", self.target_name, {
                    **self.objects[self.target_name].summary(), "seen": f"{name}, likelier by "
                    f"its place; the line believed before is {moved}"})]

    def _update(self, known: KnownObject, det: Detection, exposed: bool) -> KnownObject:
        """Take the better-founded estimate; a partial view (clipped to a domain) only grows it."""
        status: ObjectStatus = "exposed" if exposed else "detected"
        if STATUS_RANK[known.status] > STATUS_RANK[status]:
            status = known.status
        det_better = known.source == "map" or det.uncertainty_m <= known.uncertainty_m
        best, other = (det.bounds, known.bounds) if det_better else (known.bounds, det.bounds)
        unc = det.uncertainty_m if det_better else known.uncertainty_m
        if known.source == "map" and det.observed is not None and _long_axis(known.bounds) \
                is not None:
            bounds = _hull_along_long_axis(det.bounds, known.bounds)  # a cross-section of it
        elif known.source == "map":
            bounds = best  # a sensor beats the map outright
        elif det.source == known.source and det.uncertainty_m == known.uncertainty_m:
            bounds = _hull(best, other)  # two tiles of one sweep: together they are the view
        else:
            bounds = _hull_along_long_axis(best, other)  # the better cross-section, both lengths
        ferrous = det.ferrous if det.ferrous is not None else known.ferrous
        return replace(known, bounds=bounds, uncertainty_m=unc, status=status,
                       source=det.source, ferrous=ferrous)

    def _keep_mapped_position(self, record: KnownObject, det: Detection) -> list[ModelChange]:
        """The scan found a record away from the map: say so, and keep the map's place possible.

        The scan is trusted for where the object is; the mapped place stays a suspected
        obstruction (something may still be there: the scan may have seen a neighbour).
        """
        ghost = replace(record, name=record.name + AS_MAPPED, role="obstruction")
        self.objects[ghost.name] = ghost
        offset = [round(b - a, 4) for a, b in zip(record.bounds.center, det.bounds.center,
                                                  strict=True)]
        return [
            ModelChange("map_disagreed", record.name, {
                "map_bounds": record.bounds.as_dict(), "scan_bounds": det.bounds.as_dict(),
                "map_uncertainty_m": round(record.uncertainty_m, 5),
                "scan_uncertainty_m": round(det.uncertainty_m, 5), "scan_minus_map_m": offset,
                "source": det.source,
            }),
            ModelChange("object_added", ghost.name, ghost.summary()),
        ]

    def extend(self, name: str, bounds: Cuboid) -> ModelChange:
        """Record an object extended through a site face (a continuous pipeline)."""
        self.objects[name] = replace(self.objects[name], bounds=bounds)
        return ModelChange("object_extended", name, self.objects[name].summary())


def _merged(old: Observation | None, new: Observation) -> Observation:
    """The newest close view, its bare spans joined with the older view's."""
    if old is None:
        return new
    spans = sorted({*old.bare_m, *new.bare_m})
    joined: list[tuple[float, float]] = []
    for a, b in spans:
        if joined and a <= joined[-1][1] + 1e-9:
            joined[-1] = (joined[-1][0], max(joined[-1][1], b))
        else:
            joined.append((a, b))
    return replace(new, bare_m=tuple(joined))


def _views_agree(a: Observation, b: Observation) -> bool:
    """Two close views of one object: the same class (or look-alikes), section and axis."""
    if a.axis != b.axis:
        return False
    if a.material != b.material and LOOKALIKE.get(a.material) != b.material:
        return False
    slack = 3.0 * max(a.sigma_m, b.sigma_m) + 0.0127
    return all(abs(x - y) <= slack for x, y in zip(a.section_m, b.section_m, strict=True))


def displaced_from_map(record: KnownObject, det: Detection, search_m: float,
                       site: Cuboid | None = None) -> bool:
    """Tell whether `det` is `record` found away from where an unconfirmed map drew it.

    Only a map record nothing has confirmed yet, and only from a scan whose footprint spanned
    the record's mapped place across its line, as far as that place lies inside the `site`
    (so the scan looked there and did not see it where drawn; a map may draw a line beyond
    the site's edge). The detection lies outside the record's envelope but within `search_m`
    of it, and is the same kind of thing: a pipe along the same axis with a similar
    cross-section; not ferrous exactly when the map's material is not, and for a ferrous
    record ferrous or unknown (a magnetometer that missed the pipe says nothing).
    """
    if search_m <= 0.0 or record.source != "map" or record.status != "suspected":
        return False
    if det.scanned is None or (det.ferrous != record.ferrous and not (
            record.ferrous and det.ferrous is None)):
        return False
    probe = det.bounds.inflated(det.uncertainty_m)
    if _overlap_match(det, record) is not None or _collinear(probe, record):
        return False  # found where drawn, or on its line: the map was right
    if _axis_gap_m(det.bounds, record.bounds) > search_m:
        return False
    axis = _long_axis(record.bounds)
    if axis is None or _long_axis(det.bounds) not in (axis, None):
        return False
    across = 1 - axis if axis < 2 else None  # a vertical pipe has no plan line to span
    looked = det.scanned
    if across is None:
        return False
    # as long as the record's stretch under the scan, give or take half: no clutter blob
    drawn = record.bounds.intersection(looked)
    if drawn is not None and det.bounds.size[axis] < 0.5 * drawn.size[axis]:
        return False
    lo, hi = record.bounds.lo[across], record.bounds.hi[across]
    if site is not None:  # only the part of the mapped place inside the site can be looked at
        lo = min(max(lo, site.lo[across]), site.hi[across])
        hi = min(max(hi, site.lo[across]), site.hi[across])
    if not looked.lo[across] <= lo + 1e-9 or not hi - 1e-9 <= looked.hi[across]:
        return False
    others = [i for i in range(3) if i != axis]
    slack = det.uncertainty_m + record.uncertainty_m + 0.025
    return all(abs(det.bounds.size[i] - record.bounds.size[i]) <= slack for i in others)


def _overlap_match(det: Detection, obj: KnownObject) -> Cuboid | None:
    """Where `det` and `obj` share space, when one's bounds lie in the other's envelope."""
    probe = det.bounds.inflated(det.uncertainty_m)
    common = probe.intersection(obj.envelope)
    if common is not None and (probe.overlaps(obj.bounds) or det.bounds.overlaps(obj.envelope)):
        return common
    return None


def _like(det: Detection, obj: KnownObject) -> bool:
    """Whether a scan's detection could be of the pipe (or block) `obj` it overlaps.

    A pipe the scan passed over shows at least half as long as its stretch under the scan; a
    rock or a clutter echo lying over the pipe's place does not. A tool's view may be a stub.
    """
    axis = _long_axis(obj.bounds)
    if det.scanned is None or axis is None:
        return True
    drawn = obj.bounds.intersection(det.scanned)
    return drawn is None or det.bounds.size[axis] >= 0.5 * drawn.size[axis]


def _axis_gap_m(a: Cuboid, b: Cuboid) -> float:
    """Distance between two boxes' centres across the longer box's axis [m]."""
    axis = max(range(3), key=lambda i: max(a.size[i], b.size[i]))
    return max(abs(a.center[i] - b.center[i]) for i in range(3) if i != axis)


def _collinear(probe: Cuboid, obj: KnownObject) -> bool:
    """True when `probe` lies on the line of pipe `obj` (a pipeline is continuous).

    Its cross-section (grown by its own uncertainty) meets the pipe's, anywhere along the axis.
    """
    axis = max(range(3), key=lambda i: obj.bounds.size[i])
    others = [i for i in range(3) if i != axis]
    if obj.bounds.size[axis] < PIPE_ASPECT * max(obj.bounds.size[i] for i in others):
        return False
    b = obj.bounds  # the cross-sections themselves must meet, not just the two envelopes
    return all(probe.lo[i] < b.hi[i] and b.lo[i] < probe.hi[i] for i in others) and (
        probe.size[axis] >= PIPE_ASPECT * max(probe.size[i] for i in others)
        or probe.size[axis] >= max(obj.bounds.size[i] for i in others)
    )


def _hull(a: Cuboid, b: Cuboid) -> Cuboid:
    """The smallest cuboid holding both."""
    return Cuboid(
        (min(a.lo[0], b.lo[0]), min(a.lo[1], b.lo[1]), min(a.lo[2], b.lo[2])),
        (max(a.hi[0], b.hi[0]), max(a.hi[1], b.hi[1]), max(a.hi[2], b.hi[2])),
    )


def _hull_along_long_axis(primary: Cuboid, other: Cuboid) -> Cuboid:
    """`primary`'s cross-section, stretched along the pipe's axis to cover `other` too.

    The axis is the longer box's: a short close-up view of a long pipe must not turn it.
    """
    longer = primary if max(primary.size) >= max(other.size) else other
    axis = max(range(3), key=lambda i: longer.size[i])
    lo, hi = list(primary.lo), list(primary.hi)
    lo[axis] = min(lo[axis], other.lo[axis])
    hi[axis] = max(hi[axis], other.hi[axis])
    return Cuboid((lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2]))
