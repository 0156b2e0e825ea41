"""Planning knowledge: the next operating domain for scan, primary and secondary (paper 3.2.3)."""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.knowledge.decisions import Decision
from rex_bt.knowledge.rulebook import Rulebook
from rex_bt.knowledge.selp import plan_secondary
from rex_bt.knowledge.site_frame import TargetFrame, uncovered_spans
from rex_bt.record.tally import Tally
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import m_to_in
from rex_bt.world_model.model import WorldModel


@dataclass(frozen=True)
class ToolSizes:
    """The gross element each excavating tool works without moving the arm [m] (paper 2.4.1)."""

    primary: tuple[float, float, float]
    secondary: tuple[float, float, float]
    primary_tolerance_m: float
    scanner_head_m: tuple[float, float] = (0.6, 0.6)  # the scanner array's footprint [m]
    scanner_standoff_m: float = 0.1  # its height above the soil while sweeping [m]
    sensor_accuracy_per_m: float = 0.03  # the best sensor's one-sigma error per metre of range
    sensors_may_miss: bool = False  # the data sheet admits misses in range (issue 13)
    secondary_label: str = "air knife"  # the tool the secondary work names (issue 23)


def _inches(length_m: float) -> str:
    return f"{m_to_in(length_m):.0f} in"


class Planner:
    """The plan states' knowledge. Holds which regions were tried, so each is decided once."""

    def __init__(self, rules: Rulebook, tools: ToolSizes, tally: Tally) -> None:
        self.rules = rules
        self.tools = tools
        self.tally = tally
        self.decided: set[str] = set()  # regions planned or set inactive
        self.skipped: list[Decision] = []  # regions the rules set inactive, with why
        self._secondary_queue: list[Decision] = []
        self._served: set[str] = set()

    # -- scan ------------------------------------------------------------------------------
    def plan_scan(self, model: WorldModel, standoff_m: float) -> Decision:
        """Scan the whole footprint from the current floor (rule 1/2; paper steps 3 and 5)."""
        floor = model.floor_z_m()
        site = model.site
        domain = Cuboid((site.lo[0], site.lo[1], site.lo[2]), (site.hi[0], site.hi[1], floor))
        if floor >= site.hi[2]:
            region, why = "top surface", "perform a scan of the top surface"
        else:
            region = "top slice floor"
            why = (
                f"scan again from {_inches(-floor)} down, closer to the objects, for better bounds"
            )
        return Decision("scan", region, "scan_plan::site", why, domain, "down")

    # -- primary ---------------------------------------------------------------------------
    @property
    def clearance_m(self) -> float:
        """How far the primary stays from every known object: the rule, the tool, the zone."""
        r = self.rules
        return max(r.corners.clearance_m, self.tools.primary_tolerance_m, r.tolerance_zone.width_m)

    def plan_top_slice(self, model: WorldModel) -> Decision | None:
        """Rule 3: the whole footprint down to a tolerance above the closest known object."""
        if "top slice" in self.decided:
            return None
        self.decided.add("top slice")
        site = model.site
        tops = [o.envelope.hi[2] for o in model.objects.values()]
        closest_z = max(tops) if tops else site.lo[2]
        depth = site.hi[2] - closest_z
        r = self.rules
        if depth <= r.top_slice.min_depth_m:
            self.skipped.append(
                Decision(
                    "primary",
                    "top slice",
                    "prim_ex_plan::top_slice",
                    f"top slice skipped: closest object at {_inches(depth)} <= "
                    f"{_inches(r.top_slice.min_depth_m)}",
                )
            )
            return None
        bottom = closest_z + max(r.top_slice.tolerance_m, r.tolerance_zone.width_m)
        bottom = max(bottom, site.hi[2] - r.top_slice.max_depth_m)
        domain = Cuboid((site.lo[0], site.lo[1], bottom), (site.hi[0], site.hi[1], site.hi[2]))
        return Decision(
            "primary",
            "top slice",
            "prim_ex_plan::top_slice",
            f"top cut over the site, as the closest object is at {_inches(depth)} > "
            f"{_inches(r.top_slice.min_depth_m)}; down to {_inches(r.top_slice.tolerance_m)} "
            "above it",
            domain,
            "down",
        )

    def next_primary(self, model: WorldModel) -> Decision | None:
        """Rules 3-5: top slice, then the corners along the target, then the middle."""
        top = self.plan_top_slice(model)
        if top is not None:
            return top
        frame = self.frame(model)
        if frame is None:
            return None
        for corner in self.rules.corners.order:
            name = self._corner_name(corner, frame)
            if name in self.decided:
                continue
            self.decided.add(name)
            if corner == "along_target" and self._origin_reaches_end(model, frame):
                continue
            decision = self._corner(model, frame, corner, name)
            if decision is not None:
                return decision
        if "middle" not in self.decided:
            self.decided.add("middle")
            return self._middle(model, frame)
        return None

    def frame(self, model: WorldModel) -> TargetFrame | None:
        """The target-aligned frame, once the target is identified."""
        target = model.target
        if target is None:
            return None
        width = self.tools.primary[1]
        return TargetFrame.of(model.site, target.envelope, self.clearance_m, width)

    def _corner_name(self, corner: str, frame: TargetFrame) -> str:
        return "origin corner" if corner == "origin" else f"far corner along {frame.along_name}"

    def _obstacles(self, model: WorldModel, margin_m: float) -> dict[str, Cuboid]:
        return {o.name: o.envelope.inflated(margin_m) for o in model.obstructions()}

    def _bottom_z(self, model: WorldModel, frame: TargetFrame) -> float:
        return max(model.site.lo[2], frame.target.lo[2] - self.rules.corners.below_target_m)

    def _corner(
        self, model: WorldModel, frame: TargetFrame, corner: str, name: str
    ) -> Decision | None:
        """Rule 4: from a site corner along the target, below it, clear of every known object."""
        site = model.site
        clear = self.clearance_m
        c0, c1 = frame.band(clear, self.rules.corners.wall_margin_m)
        z_top = model.floor_z_m()
        z_bot = self._bottom_z(model, frame)
        a_lo, a_hi = frame.along_range(site)
        from_lo = corner == "origin"
        blocked_by: list[str] = []
        obstacles = self._obstacles(model, clear)
        for _ in range(len(obstacles) + 1):
            column = frame.box((a_lo, a_hi), (c0, c1), (z_bot, z_top))
            hits = [(n, o) for n, o in obstacles.items() if self.tally.hits(column, o)]
            if not hits:
                break
            for n, o in hits:
                o_lo, o_hi = frame.along_range(o)
                if from_lo and o_lo > a_lo:
                    a_hi = min(a_hi, o_lo)
                elif not from_lo and o_hi < a_hi:
                    a_lo = max(a_lo, o_hi)
                else:  # it runs over the corner itself: stay above it
                    z_bot = max(z_bot, o.hi[2])
                blocked_by.append(n)
        el = self.tools.primary
        if a_hi - a_lo < el[0] or c1 - c0 < el[1] or z_top - z_bot < el[2]:
            self.skipped.append(
                Decision(
                    "primary",
                    name,
                    "prim_ex_plan::corner",
                    f"{name} too small for the primary tool",
                    None,
                )
            )
            return None
        domain = frame.box((a_lo, a_hi), (c0, c1), (z_bot, z_top))
        why = (
            f"excavate along the target from the {name}, to {_inches(-z_bot)} deep, "
            "below the target"
        )
        if blocked_by:
            why += f"; stopped {_inches(clear)} short of {', '.join(sorted(set(blocked_by)))}"
        return Decision("primary", name, "prim_ex_plan::corner", why, domain, "down")

    def _origin_reaches_end(self, model: WorldModel, frame: TargetFrame) -> bool:
        done = [d for d in model.completed("primary") if d.name == "origin corner"]
        return (
            bool(done)
            and frame.along_range(done[0].region)[1] >= frame.along_range(model.site)[1] - 1e-6
        )

    def _middle(self, model: WorldModel, frame: TargetFrame) -> Decision | None:
        """Rule 5: between the corners, along the target, down to just above an obstruction."""
        corners = [d for d in model.completed("primary") if "corner" in d.name]
        if len(corners) < 2:
            return None
        spans = sorted(frame.along_range(d.region) for d in corners)
        gap = (spans[0][1], spans[-1][0])
        if gap[1] - gap[0] <= 1e-3:
            return None  # the corners' faces meet
        c0, c1 = frame.band(self.clearance_m, self.rules.corners.wall_margin_m)
        z_top = model.floor_z_m()
        z_bot = self._bottom_z(model, frame)
        column = frame.box(gap, (c0, c1), (z_bot, z_top))
        margin = max(self.rules.middle.clearance_m, self.rules.tolerance_zone.width_m)
        hits = [
            (n, o) for n, o in self._obstacles(model, margin).items() if self.tally.hits(column, o)
        ]
        for _, o in hits:
            z_bot = max(z_bot, o.hi[2])
        if z_top - z_bot <= 1e-3:
            self.skipped.append(
                Decision(
                    "primary",
                    "middle",
                    "prim_ex_plan::middle",
                    "middle skipped: no soil between the floor and the obstruction's tolerance",
                )
            )
            return None
        above = f" to just above {', '.join(sorted(n for n, _ in hits))}" if hits else ""
        why = f"excavate between the corners along {frame.along_name}{above}"
        domain = frame.box(gap, (c0, c1), (z_bot, z_top))
        return Decision("primary", "middle", "prim_ex_plan::middle", why, domain, "down")

    # -- secondary -------------------------------------------------------------------------
    def next_secondary(self, model: WorldModel) -> Decision | None:
        """Rule 7: from each completed working domain, SELP's bounding excavations in turn."""
        frame = self.frame(model)
        if frame is None:
            return None
        if not self._secondary_queue:
            for wd in model.completed("primary"):
                if wd.name == "top slice" or wd.name in self._served:
                    continue
                self._served.add(wd.name)
                self._secondary_queue.extend(self._selp(model, frame, wd.name, wd.region))
                if self._secondary_queue:
                    break
        if not self._secondary_queue and self.rules.secondary.trench_uncovered:
            self._secondary_queue.extend(self._trenches(model, frame))
        return self._secondary_queue.pop(0) if self._secondary_queue else None

    def _trenches(self, model: WorldModel, frame: TargetFrame) -> list[Decision]:
        """Air-knife trenches along the lengths of the target no working domain reached."""
        if "trench" in self.decided:
            return []
        self.decided.add("trench")
        target = frame.target.intersection(model.site) or frame.target
        spans = [frame.along_range(d.region) for d in model.completed("secondary")]
        beyond = self.rules.secondary.beyond_target_m
        across = (max(target.lo[frame.across] - beyond, model.site.lo[frame.across]),
                  min(target.hi[frame.across] + beyond, model.site.hi[frame.across]))
        z = (self._bottom_z(model, frame), model.floor_z_m())
        out = []
        for k, span in enumerate(uncovered_spans(spans, frame.along_range(target)), start=1):
            out.append(Decision(
                "secondary", f"trench {k}", "sec_ex_plan::trench",
                f"no domain reached the target between {_inches(span[0])} and "
                f"{_inches(span[1])} along {frame.along_name}: trench it with the air knife "
                "from above",
                frame.box(span, across, z), "down",
            ))
        return out

    def _selp(
        self, model: WorldModel, frame: TargetFrame, wd_name: str, region: Cuboid
    ) -> list[Decision]:
        r = self.rules
        obstacles = {o.name: o.envelope for o in model.obstructions()}
        boxes = plan_secondary(
            frame,
            region,
            model.floor_z_m(),
            min(self._bottom_z(model, frame), region.lo[2]),
            r.secondary.beyond_target_m,
            r.secondary.merge_distance_m,
            obstacles,
            self.tally,
        )
        out = []
        for k, b in enumerate(boxes, start=1):
            names = ", ".join(b.obstacles)
            if b.kind == "beneath":
                what = f"around and beneath {names}" if names else "beneath the working domain"
                why = f"excavate {what}, from the {wd_name}"
            else:
                under = f" under {names}" if names else ""
                why = (
                    f"from the {wd_name}, advance its face{under} toward and beyond the "
                    "target's far face"
                )
            out.append(
                Decision(
                    "secondary",
                    f"{wd_name} / SELP box {k}",
                    "sec_ex_plan::selp",
                    why,
                    b.region,
                    b.heading,
                    working_domain=wd_name,
                )
            )
        return out
