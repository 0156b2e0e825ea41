"""Evaluation knowledge: after each activity, which path to enable next (paper 3.2.2-3.2.3).

The evaluate state asks the planner for the next domain itself, as the paper's evaluation rules
do, and keeps it pending for the next plan state.
"""

from __future__ import annotations

from dataclasses import dataclass

from rex_bt.knowledge.decisions import SLIT_RULE, Decision
from rex_bt.knowledge.planning import Planner
from rex_bt.knowledge.site_frame import uncovered_spans
from rex_bt.knowledge.verification import look_at, rivals
from rex_bt.vocabulary import ActivityName, PathName, TransitionOutcome
from rex_bt.world.geometry import Cuboid
from rex_bt.world.units import format_ft_in
from rex_bt.world_model.identity import describe_view
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import ModelChange

BARE_SLACK_FRACTION = 0.02  # of the target's length the close view may leave unseen bare
BELOW_BOTTOM_M = 0.0254  # a clear-up reaches this far below the target's bottom [m]


def rejected_reason(model: WorldModel) -> str:
    """`; uncovered found_2 (2.0 in plastic along x over 8 in), not the target: ...`."""
    if not model.rejected or model.record is None:
        return ""
    parts = [f"{r.name} ({describe_view(r.seen)}, {r.why}, confidence {r.confidence:.2f})"
             for r in model.rejected]
    return (f"; uncovered {'; '.join(parts)}: not {model.record.name} "
            f"({model.record.describe()})")


@dataclass(frozen=True)
class Transition:
    """The enabled path out of an evaluate state, and why."""

    path: PathName
    rule: str
    reason: str
    outcome: TransitionOutcome | None = None  # set when path == "stop"


class Knowledge:
    """The rulebook's planning and evaluation, one object per run."""

    _cleared: tuple[tuple[float, float], ...] = ()  # spans a clear-up was sent for (issue 28)
    _looked: tuple[str, ...] = ()  # scanned rivals a close look was sent for
    changes: tuple[ModelChange, ...] = ()  # world-model changes the evaluation made, to publish

    def take_changes(self) -> list[ModelChange]:
        """The world-model changes the rules made since the last call (for the event stream)."""
        out, self.changes = list(self.changes), ()
        return out

    def __init__(self, planner: Planner) -> None:
        self.planner = planner
        self.rules = planner.rules
        self.scans_done = 0
        self.pending: Decision | None = None

    def after_preplan(self) -> Transition:
        """Rule 1: after preplan, always scan."""
        return Transition("scan", "preplan::always_scan", "gather information before excavating")

    def after_scan(self, model: WorldModel) -> Transition:
        """Rule 2: no target: scan again, then a top slice and a scan, then stop."""
        self.scans_done += 1
        if model.target is not None:
            return self._next_work(model, "scan_eval::target_known")
        if self.scans_done < self.rules.scan.scans_before_top_slice:
            return Transition(
                "scan", "scan_eval::scan_again", "no target after the scan: scan again"
            )
        if "top slice" not in self.planner.decided:
            top = self.planner.plan_top_slice(model)
            if top is not None:
                self.pending = top
                return Transition(
                    "primary",
                    "scan_eval::top_slice_then_scan",
                    "target still not found: cut a top slice, then scan closer",
                )
        return Transition(
            "stop",
            "scan_eval::not_found",
            f"target not found after {self.scans_done} scans and the top slice",
            outcome="not_found",
        )

    def after_primary(self, model: WorldModel, region: str) -> Transition:
        """Scan again after the top slice; all primary work before any secondary (rule 6)."""
        scan = self.rules.scan
        if region == "top slice" and (scan.rescan_after_top_slice or model.target is None):
            return Transition(
                "scan",
                "prim_eval::top_slice_rescan",
                "scan the top slice's floor: closer sensors, better bounds",
            )
        return self._next_work(model, "prim_eval::next")

    def after_secondary(self, model: WorldModel) -> Transition:
        """Rule 7, then rule 8: stop when the excavations run the target's length."""
        return self._next_work(model, "sec_ex_eval::next")

    def _next_work(self, model: WorldModel, rule: str) -> Transition:
        primary = self.planner.next_primary(model)
        if primary is not None:
            self.pending = primary
            return Transition("primary", rule, f"primary work left: {primary.region}")
        secondary = self.planner.next_secondary(model)
        if secondary is not None:
            self.pending = secondary
            return Transition("secondary", rule, "primary work done: secondary around the target")
        return self._stop(model)

    def _verify(self, model: WorldModel, want: tuple[float, float]) -> Transition | None:
        """Issue 28: the close views must show the target bare along its whole length.

        None when they do (the stop is `exposed`); else the transition that follows: the air
        knife clearing what is still covered once, then `unreachable`; `ambiguous` when another
        uncovered object matches the target's record as well.
        """
        target, record = model.target, model.record
        if target is None or record is None:
            return None
        if not model.seen_as_target(target.seen):
            return Transition("stop", "identity::unseen",
                              "no close view shows the target where it was dug"
                              + rejected_reason(model), outcome="not_found")
        if not model.on_locate(target.bounds, target.uncertainty_m):
            assert model.locate is not None
            off = model.locate_sigmas(target.bounds, target.uncertainty_m)
            self.changes = (*self.changes, *model.doubt_target(
                "a line the locator's signal is not on", target.bounds))
            return Transition("stop", "identity::off_locate",
                              f"the locator reads the target line {off:.1f} sigma from the line "
                              "uncovered: it is another line", outcome="not_found")
        search_m = max(self.rules.map.search_m, self.rules.identity.search_band_m)
        found = rivals(model, search_m, self.planner.tools.sensors_may_miss, self._looked)
        sure = self.rules.identity.min_confidence
        likelier = found.likelier(sure)
        if likelier is not None:
            self.changes = (*self.changes, *model.retarget(likelier))
            return self._next_work(model, "identity::retarget")
        if found.doubt(sure) and found.seen:
            names = ", ".join(name for _, name in found.seen)
            return Transition("stop", "identity::ambiguous",
                              f"{target.name} and {names} both match the record of {record.name}"
                              f" ({record.describe()}) and neither place fits its drawn line "
                              f"{100 * sure:.0f} % surely: a person must decide",
                              outcome="ambiguous")
        frame = self.planner.frame(model)
        assert frame is not None
        unlooked = [o for _, o in found.scanned]
        if found.doubt(sure) and unlooked:
            self._looked = (*self._looked, unlooked[0].name)
            self.pending = look_at(model, unlooked[0], frame,
                                   self.planner.tools.secondary[frame.along])
            return Transition("secondary", "identity::look",
                              f"{unlooked[0].name} may be the target as well: look at it first")
        assert target.seen is not None
        if model.drawn is not None:  # a line runs on as far as the work order draws it
            drawn = frame.along_range(model.drawn.bounds.intersection(model.site)
                                      or model.drawn.bounds)
            want = (min(want[0], drawn[0]), max(want[1], drawn[1]))
        missing = uncovered_spans(list(target.seen.bare_m), want)
        short_m = sum(b - a for a, b in missing)
        if short_m <= BARE_SLACK_FRACTION * (want[1] - want[0]):
            return None
        todo = [span for span in missing if span not in self._cleared]
        if todo:
            self._cleared = (*self._cleared, *todo)
            beyond = self.rules.secondary.beyond_target_m
            bounds = target.bounds
            across = (max(bounds.lo[frame.across] - beyond, model.site.lo[frame.across]),
                      min(bounds.hi[frame.across] + beyond, model.site.hi[frame.across]))
            z = (max(model.site.lo[2], bounds.lo[2] - BELOW_BOTTOM_M), model.floor_z_m())
            lo, hi = min(a for a, _ in todo), max(b for _, b in todo)
            self.pending = Decision(
                "secondary", "shell clear-up", "identity::clear_shell",
                f"the target is still covered over {format_ft_in(short_m)} of its length: "
                "the air knife clears its top and sides there",
                frame.box((lo, hi), across, z), "down")
            return Transition("secondary", "identity::clear_shell",
                              "the close view shows soil left on the target")
        return Transition("stop", "identity::covered",
                          f"the target stays covered over {format_ft_in(short_m)} of its "
                          "length after the air knife's clear-up", outcome="unreachable")

    def plan(self, activity: ActivityName) -> Decision | None:
        """The decision the evaluation left for this activity's plan state."""
        decision, self.pending = self.pending, None
        if decision is not None and decision.activity == activity:
            return decision
        return None

    def _stop(self, model: WorldModel) -> Transition:
        """Rule 8: exposed when the excavations run the target's whole length in the site."""
        target = model.target
        if target is None:
            return Transition("stop", "stop::no_target", "no target known" + rejected_reason(model),
                              outcome="not_found")
        if (self.rules.identity.search and model.record is not None
                and not model.seen_as_target(target.seen)):
            # nothing dug showed the target: search for it (potholes) before any other verdict
            return Transition("stop", "identity::unseen",
                              "no close view shows the target where it was dug"
                              + rejected_reason(model), outcome="not_found")
        frame = self.planner.frame(model)
        assert frame is not None
        want = frame.along_range(Cuboid.intersection(target.bounds, model.site) or target.bounds)
        spans = [frame.along_range(d.region) for d in model.completed("secondary")
                 if d.rule != SLIT_RULE]  # the slit stops above the target: no exposure
        missing = uncovered_spans(spans, want)
        covered = (want[1] - want[0]) - sum(b - a for a, b in missing)
        if covered >= (want[1] - want[0]) - 1e-3:
            doubt = self._verify(model, want)
            if doubt is not None:
                return doubt
            return Transition(
                "stop",
                "stop::exposed",
                "the excavations extend along the length of the target: excavation complete",
                outcome="exposed",
            )
        return Transition(
            "stop",
            "stop::unreachable",
            f"no rule can clear the target along {frame.along_name} over "
            f"{format_ft_in(want[1] - want[0] - covered)} of its length",  # as the listing speaks
            outcome="unreachable",
        )
