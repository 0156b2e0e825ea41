"""What the supervisor believes: known objects, the target's identity, working/operating domains.

It starts from the preplan only (utility-map objects, inflated by their uncertainty) and learns the
rest from the ground's reports. It never reads the truth. Paper section 3.2.1.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import replace

from rex_bt.interface import Detection, Locate, Observation
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.identity import Place, TargetRecord, describe_view, match
from rex_bt.world_model.identity import long_axis as _long_axis
from rex_bt.world_model.looks import Look
from rex_bt.world_model.matching import (
    alike,
    axis_gap_m,
    collinear,
    displaced_from_map,
    hull,
    hull_along_long_axis,
    merged_view,
    overlap_match,
    views_agree,
)
from rex_bt.world_model.objects import (
    AS_MAPPED,
    LOCATE_SIGMAS,
    MIN_REACH_M,
    STATUS_RANK,
    Domain,
    KnownObject,
    ModelChange,
    ObjectStatus,
    Rejected,
)
from rex_bt.world_model.places import far_view_of_target, likeliest_record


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
                updated = replace(updated, seen=merged_view(match.seen, det.observed))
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
                common = overlap_match(det, obj)
                if common is None and far_view_of_target(self, det, name):
                    pairs.append((-2.0, k, name))  # the record's line, found off the map
                    continue
                if common is not None and alike(det, obj):  # no blob is taken for a pipe
                    probe_m3, envelope_m3 = probe.volume, obj.envelope.volume
                    share = common.volume / max(probe_m3 + envelope_m3 - common.volume, 1e-12)
                    if name == self.target_name and det.observed is not None:
                        share = 2.0  # a view that matches the record is the target's first
                    pairs.append((-share, k, name))
                elif collinear(probe, obj):  # the next stretch of a known pipe
                    pairs.append((0.0, k, name))
                elif displaced_from_map(obj, det, self.map_search_m, self.site):  # the map was off
                    pairs.append((1.0 + axis_gap_m(det.bounds, obj.bounds), k, name))
        out: dict[int, KnownObject] = {}
        taken: set[str] = set()
        for _, k, name in sorted(pairs):
            if k not in out and name not in taken:
                out[k] = self.objects[name]
                taken.add(name)
        return out

    def _may_be(self, seen: Observation, name: str, obj: KnownObject, det_bounds: Cuboid,
                ) -> bool:
        """Whether a close view may be of known object `obj` (issue 28).

        Not the target's unless it matches the record; not of an object seen up close
        before unless the two views agree.
        """
        if name == self.target_name and self.record is not None:
            return (self.seen_as_target(seen) and self.on_locate(det_bounds)
                    and likeliest_record(self, seen, det_bounds) == self.target_name)
        if name == self.target_name + AS_MAPPED and self.seen_as_target(seen):
            return False  # the target's view, not the mapped place's ghost
        record = self.records.get(name.removesuffix(AS_MAPPED))
        if obj.seen is None and record is not None:  # not what the map says is there
            return match(record, seen).confidence >= self.min_confidence
        return obj.seen is None or views_agree(obj.seen, seen)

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
            bounds = hull_along_long_axis(new.bounds, self.drawn.bounds)  # the line runs on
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
            bounds = hull_along_long_axis(det.bounds, known.bounds)  # a cross-section of it
        elif known.source == "map":
            bounds = best  # a sensor beats the map outright
        elif det.source == known.source and det.uncertainty_m == known.uncertainty_m:
            bounds = hull(best, other)  # two tiles of one sweep: together they are the view
        else:
            bounds = hull_along_long_axis(best, other)  # the better cross-section, both lengths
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
