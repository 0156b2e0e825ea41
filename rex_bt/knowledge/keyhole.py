"""The keyhole planner (issue 12): plan the exposure trench itself, tool by tool.

1. The auger: every part of a target-wide trench outside every known object's tolerance zone,
   in layers from the top down, as narrow as the auger (`trench.auger_blocks`).
2. When the target is known only loosely, one auger-length stretch is opened as wide as its
   envelope and the air knife uncovers a full cross-section there (the *probe*): the exposure
   tightens the target along its whole length, so the rest of the air-knife trench is narrow.
3. A rescan from the trench floor only where the scanner fits and the closer view tightens the
   target enough (`rescan_decision`); a scanner that may miss: a slit first, rescans (`unseen`).
4. The air knife: what is left of the trench, all inside tolerance zones, around and beneath what
   lies in its path (SELP step 3 merges close obstacles), along the trench from the probe's end.
"""

from __future__ import annotations

from rex_bt.knowledge import unseen, wall_cuts
from rex_bt.knowledge.decisions import SLIT_RULE, Decision
from rex_bt.knowledge.keyhole_probe import opened_floor, probe_span, probed_target
from rex_bt.knowledge.keyhole_rescan import SCAN_TRENCH_WALL_MARGIN_M, floor_rescan
from rex_bt.knowledge.keyhole_trench import (
    auger_decision,
    depths,
    inches,
    probe_opened,
    probe_stretch,
)
from rex_bt.knowledge.planning import Planner, ToolSizes
from rex_bt.knowledge.risk import StrikeRisk
from rex_bt.knowledge.rulebook import Rulebook
from rex_bt.knowledge.selp import _merge_and_number
from rex_bt.knowledge.site_frame import TargetFrame, lance_wide, merge_along
from rex_bt.knowledge.trench import AugerBlock, Span, Station, Zone, auger_blocks
from rex_bt.record.tally import Tally
from rex_bt.strategies import _subtract
from rex_bt.world.geometry import Cuboid
from rex_bt.world_model.model import WorldModel

MIN_PIECE_M = 0.01  # air-knife pieces thinner than this are left (they hold no shell cell) [m]
FACE_SNAP_M = 0.05  # a target ending this close to a site face runs through it [m]


class KeyholePlanner(Planner):
    """The trench's auger layers, probe, rescan and air-knife pieces, planned once each."""

    def __init__(self, rules: Rulebook, tools: ToolSizes, tally: Tally) -> None:
        super().__init__(rules, tools, tally)
        self._primary: list[Decision] | None = None
        self._air: list[Decision] | None = None
        self._probe: Decision | None = None
        self._probe_sent = False
        self._coarse: Cuboid | None = None  # the target's envelope before the probe
        self._rescan_checked = False
        self._rescan: Decision | None = None
        self._slit: Decision | None = None  # the air-knife slit before the auger (issue 13)
        self._slit_planned = False
        self._slit_sent = False
        self._no_deeper = False  # a deeper rescan was found not to fit
        self._looks: dict[str, tuple[float, ...]] = {}  # record -> heights of empty looks [m]
        self.note = ""  # what the next decision's reason should add (no rescan, map records)

    _epoch = 0  # the world model's `target_epoch` the plan was made for (issue 28)
    risk: StrikeRisk | None = None  # the run's strike-risk ledger (`make_knowledge`)
    _cut: Decision | None = None  # the air knife's cross slit before the auger (issue 29)
    _cut_sent = False

    def _sync(self, model: WorldModel) -> None:
        """Plan the trench afresh once the target's believed place was given up."""
        if self._epoch == model.target_epoch:
            return
        self._epoch = model.target_epoch
        self._primary = self._air = self._probe = self._rescan = self._slit = self._cut = None
        self._coarse = None
        self._probe_sent = self._rescan_checked = self._slit_planned = False
        self._slit_sent = self._no_deeper = self._cut_sent = False

    # -- geometry --------------------------------------------------------------------------
    @property
    def zone_m(self) -> float:
        """How far the auger keeps from every known object's envelope [m]."""
        return self.clearance_m + self.rules.keyhole.zone_margin_m

    def _widths(self, frame: TargetFrame) -> tuple[float, float, float]:
        """Auger width across, auger length along, air-knife width across [m]."""
        p, s = self.tools.primary, self.tools.secondary
        if frame.along == 0:
            return p[1], p[0], s[1]
        return p[0], p[1], s[0]

    def _zones(self, model: WorldModel, frame: TargetFrame) -> list[Zone]:
        out = []
        for name, obj in sorted(model.objects.items()):
            z = obj.envelope.inflated(self.zone_m)
            out.append(Zone(name, frame.along_range(z), frame.across_range(z), (z.lo[2], z.hi[2])))
        return out

    def _along(self, model: WorldModel, frame: TargetFrame) -> Span:
        """The trench's length: the target's inside the site, to a site face it nearly meets.

        A scanned pipe may stop a hair short of the face it runs through; rule 8 asks for the
        excavations to run its whole length once it is uncovered there.
        """
        target = frame.target.intersection(model.site) or frame.target
        lo, hi = frame.along_range(target)
        s_lo, s_hi = frame.along_range(model.site)
        return (s_lo if lo - s_lo < FACE_SNAP_M else lo, s_hi if s_hi - hi < FACE_SNAP_M else hi)

    def _around(self, frame: TargetFrame, half_m: float, min_width_m: float) -> Span:
        """The across range `half_m` past the target's envelope, at least `min_width_m` wide."""
        lo, hi = frame.across_range(frame.target)
        lo, hi = lo - half_m, hi + half_m
        if hi - lo < min_width_m:
            c = (lo + hi) / 2
            lo, hi = c - min_width_m / 2, c + min_width_m / 2
        s_lo, s_hi = frame.across_range(frame.site)
        shift = max(0.0, s_lo - lo) - max(0.0, hi - s_hi)
        return max(lo + shift, s_lo), min(hi + shift, s_hi)

    def _blocks(self, model: WorldModel, frame: TargetFrame, stations: list[Station]
                ) -> list[AugerBlock]:
        width, length, _ = self._widths(frame)
        reach = (min(s.across[0] for s in stations) - width, max(s.across[1] for s in stations)
                 + width)
        zones = [z for z in self._zones(model, frame)
                 if z.across[0] < reach[1] and reach[0] < z.across[1]]
        floor = max(model.site.lo[2], frame.target.lo[2])
        self.tally.clips += len(zones) * len(stations)  # each station clipped against each zone
        return auger_blocks(stations, zones, frame.across_range(model.site), model.floor_z_m(),
                            floor, width, length)

    # -- primary ---------------------------------------------------------------------------
    def next_primary(self, model: WorldModel) -> Decision | None:
        """The auger's trench layers, planned once from what is known after the scan."""
        self._sync(model)
        frame = self.frame(model)
        if frame is None:
            return None
        if self._slit_first(model, frame):
            return None  # the slit is the next secondary, before any auger work
        ran_on = wall_cuts.run_on(model)
        if ran_on and self._primary:  # auger work left: planned again, clear of all the line
            self.add_note(f"{', '.join(ran_on)} uncovered: believed to run on through the site")
            self._primary = None
        if self._primary is None:
            if self._slit is not None and self._slit.domain is not None:
                ran_on = unseen.extend_crossings(model, frame, self._slit.domain)
                if ran_on:
                    self.add_note(f"the slit uncovered {', '.join(ran_on)}: believed to run on "
                                  "across the site")
            dug = model.working_regions()
            self._primary = [d for d in self._plan_auger(model, frame) if d.domain is None
                             or not any(w.contains(d.domain) for w in dug)]
        return self._with_note(self._primary.pop(0)) if self._primary else None

    def add_note(self, text: str) -> None:
        """Say `text` in the next decision's reason."""
        self.note = f"{self.note}; {text}" if self.note else text

    def _slit_first(self, model: WorldModel, frame: TargetFrame) -> bool:
        """True while the rulebook's slit is planned and not yet sent."""
        if not (self.rules.keyhole.slit and self.tools.sensors_may_miss) or (
                self._primary is not None):
            return False
        if not self._slit_planned:
            self._slit_planned = True
            _, _, knife = self._widths(frame)
            bottom = max(model.site.lo[2], frame.target.hi[2] + self.zone_m)
            along = self._along(model, frame)
            self._slit = unseen.slit_decision(model, frame, along, knife, bottom,
                                              self.tools.secondary_label)
            self._slit_sent = self._slit is None
            self._cut = wall_cuts.cut_decision(model, frame, self._auger_box(model, frame, along),
                                               self.risk, self.rules, self.tools, self._slit)
            self._cut_sent = self._cut is None
        return not (self._slit_sent and self._cut_sent)

    def _auger_box(self, model: WorldModel, frame: TargetFrame, along: Span) -> Cuboid | None:
        """What the auger's trench would work as planned now, the probe's wide stretch too."""
        narrow = wall_cuts.trench_across(model, frame, self.rules.keyhole.margin_m)
        probe = model.target is not None and (
            model.target.uncertainty_m > self.rules.keyhole.probe_uncertainty_m)
        wide = self._around(frame, self.rules.secondary.beyond_target_m, self._widths(frame)[0])
        return wall_cuts.blocks_box(frame, self._blocks(model, frame, [Station(along, narrow)]),
                                    wide if probe else None)

    def count_looks(self, model: WorldModel) -> None:
        """The scan just done, counted against the map records it covered and did not see."""
        for text in unseen.count_last_scan(model, self.rules.map, self.tools.scanner_standoff_m,
                                           self._looks):
            self.add_note(text)

    def _plan_auger(self, model: WorldModel, frame: TargetFrame) -> list[Decision]:
        width, length, _ = self._widths(frame)
        target = model.target
        assert target is not None
        along = self._along(model, frame)
        # the auger opens the target's best-estimate section plus the margin, at least its width
        lo, hi = frame.across_range(target.bounds)
        centre = (lo + hi) / 2
        narrow = wall_cuts.trench_across(model, frame, self.rules.keyhole.margin_m)
        blocks = self._blocks(model, frame, [Station(along, narrow)])
        probe = None
        if target.uncertainty_m > self.rules.keyhole.probe_uncertainty_m:
            probe = probe_stretch(blocks, target.name, along, max(length, width))
        if probe is not None:
            wide = self._around(frame, self.rules.secondary.beyond_target_m, width)
            stations = [Station(s, narrow) for s in ((along[0], probe[0]), (probe[1], along[1]))
                        if s[1] - s[0] > 1e-6]
            stations.append(Station(probe, wide))
            stations.sort(key=lambda s: s.along)
            with_probe = self._blocks(model, frame, stations)
            opened = probe_opened(with_probe, target.name, probe)
            if opened is not None:
                across = (max(opened[0], wide[0]), min(opened[1], wide[1]))
                if across[0] < centre < across[1]:
                    blocks = with_probe
                    self._probe = self._probe_decision(model, frame, probe, across, with_probe)
                    self._coarse = frame.target
        if self._probe is None:
            probe = None
            self._knife_probe(model, frame, along, blocks)
        return [auger_decision(model, frame, b, k, probe) for k, b in enumerate(blocks, 1)]

    def _knife_probe(self, model: WorldModel, frame: TargetFrame, along: Span,
                     blocks: list[AugerBlock]) -> None:
        """Where the auger cannot reach the target's zone, the air knife's probe all the same.

        Only with a rulebook `probe_length`: the knife digs the trench's depth there anyway, and
        one short cross-section makes the rest of its trench narrow.
        """
        target, length = model.target, self.rules.keyhole.probe_length_m
        if target is None or length <= 0.0 or (
                target.uncertainty_m <= self.rules.keyhole.probe_uncertainty_m):
            return
        _, _, knife = self._widths(frame)
        span = probe_span(along, length, model.site.hi[2] - max(model.site.lo[2],
                                                                 frame.target.lo[2]))
        if span == along:
            return  # too deep for a short slot, and the whole trench is no probe
        wide = self._around(frame, self.rules.secondary.beyond_target_m, knife)
        floor = opened_floor(blocks, span, wide, model.floor_z_m())
        self._probe = self._probe_decision(model, frame, span, wide, blocks, floor)
        self._coarse = frame.target

    def _probe_decision(self, model: WorldModel, frame: TargetFrame, probe: Span, wide: Span,
                        blocks: list[AugerBlock], floor: float | None = None) -> Decision:
        if floor is None:
            floor = min((b.z[0] for b in blocks if b.along[0] <= probe[0] + 1e-6
                         and probe[1] <= b.along[1] + 1e-6), default=model.floor_z_m())
        bottom = max(model.site.lo[2], frame.target.lo[2])
        target = model.target
        assert target is not None
        knife = probe_span(probe, self.rules.keyhole.probe_length_m, model.site.hi[2] - bottom)
        why = (f"{self.tools.secondary_label} a probe across the target's whole envelope (it is "
               f"known to {inches(target.uncertainty_m)}), {inches(knife[0])} to "
               f"{inches(knife[1])} along "
               f"{frame.along_name}, {depths((bottom, floor), model.floor_z_m())}: a full "
               "cross-section uncovered tightens the target along its length")
        return Decision("secondary", "probe", "keyhole::probe", why,
                        frame.box(knife, wide, (bottom, floor)), "down")

    # -- rescan ----------------------------------------------------------------------------
    def rescan_decision(self, model: WorldModel) -> Decision | None:
        """Once the auger is done: a scan of the trench floor, if it fits and tightens enough.

        With a rulebook `rescan_step` and a scanner that may miss, after every auger layer
        instead: a scan from the floor
        once it lies that much below the last scan's (`unseen.deeper_rescan`), and the rest of
        the auger's trench planned again from what it showed.
        """
        if self.rules.keyhole.rescan_step_m > 0.0 and self.tools.sensors_may_miss:
            if self._primary is None or self._no_deeper:
                return None
            head = self.tools.scanner_head_m
            self._rescan, why = unseen.deeper_rescan(model, head, SCAN_TRENCH_WALL_MARGIN_M,
                                              self.rules.keyhole.rescan_step_m)
            if why:
                self._no_deeper = True  # the trench only narrows going down
                self.add_note(why)
            if self._rescan is not None and self._primary:
                self._primary = None  # planned again, below what is dug, once it is seen
            return self._rescan
        if self._rescan_checked or self._primary is None or self._primary:
            return None
        self._rescan_checked = True
        self._rescan, why = floor_rescan(model, self.tools, self.rules.keyhole.rescan_gain_m)
        if why:
            self.note = why
        return self._rescan

    def plan_scan(self, model: WorldModel, standoff_m: float) -> Decision:
        """The rescan the evaluation chose, else the paper's scan of the whole footprint."""
        if self._rescan is not None:
            decision, self._rescan = self._rescan, None
            self._probe = None  # the closer view tightened the target instead
            return decision
        return super().plan_scan(model, standoff_m)

    # -- secondary -------------------------------------------------------------------------
    def next_secondary(self, model: WorldModel) -> Decision | None:
        """The probe first (when planned), then the air-knife trench from what is known then."""
        self._sync(model)
        frame = self.frame(model)
        if frame is None:
            return None
        if self._slit_first(model, frame):
            if self._slit_sent:  # then the cross slit (issue 29)
                self._cut_sent = True
                assert self._cut is not None
                return self._with_note(self._cut)
            self._slit_sent = True
            assert self._slit is not None
            return self._with_note(self._slit)
        if self._probe is not None and not self._probe_sent:
            self._probe_sent = True
            return self._with_note(self._probe)
        if self._air is None:
            self._air = self._plan_air(model, frame)
        return self._with_note(self._air.pop(0)) if self._air else None

    def _with_note(self, d: Decision) -> Decision:
        if not self.note:
            return d
        note, self.note = self.note, ""
        return Decision(d.activity, d.region, d.rule, f"{d.reason}; {note}", d.domain, d.heading)

    def _probed_frame(self, model: WorldModel, frame: TargetFrame) -> TargetFrame:
        """The target as the probe left it (`keyhole_probe.probed_target`)."""
        if self._coarse is None or self._probe is None or self._probe.domain is None:
            return frame
        record, target = model.record, model.target
        width = record.section_m[0] if record is not None else None
        slack = target.uncertainty_m if target is not None else 0.0
        box = probed_target(frame, self._coarse, self._probe.domain, width, slack)
        return TargetFrame(frame.along, frame.across, frame.side, frame.site, box)

    def _plan_air(self, model: WorldModel, frame: TargetFrame) -> list[Decision]:
        _, _, knife = self._widths(frame)
        frame = self._probed_frame(model, frame)
        across = self._around(frame, self.rules.keyhole.margin_m, knife)
        along = self._along(model, frame)
        top = model.floor_z_m()
        bottom = max(model.site.lo[2], frame.target.lo[2])
        pieces = [frame.box(along, across, (bottom, top))]
        for done in [d.region for d in model.completed() if d.activity != "scan" and d.rule
                     != SLIT_RULE]:  # the knife passes the slit again: rule 8 needs its span
            pieces = [q for p in pieces for q in _subtract(p, done, self.tally)]
        # thin across or in depth: no shell cell in it; thin along it still closes the length
        pieces = [lance_wide(p, frame, across, knife / 2) for p in pieces
                  if p.size[frame.across] >= MIN_PIECE_M and p.size[2] >= MIN_PIECE_M]
        pieces.sort(key=lambda p: (round(frame.along_range(p)[0], 4), -p.hi[2]))
        out: list[Decision] = []
        for k, piece in enumerate(merge_along(pieces, frame), start=1):
            out += self._selp_piece(model, frame, piece, k)
        return out

    def _selp_piece(self, model: WorldModel, frame: TargetFrame, piece: Cuboid, k: int
              ) -> list[Decision]:
        """One air-knife piece; around and beneath the obstacles in it (SELP steps 3-5)."""
        top = model.floor_z_m()
        obstacles = [(o.name, o.envelope) for o in model.obstructions()
                     if self.tally.hits(piece, o.envelope)]
        zones = sorted(n for n, o in model.objects.items()
                       if piece.overlaps(o.envelope.inflated(self.zone_m)))
        lo, hi = frame.along_range(piece)
        span = f"{inches(lo)} to {inches(hi)} along"
        where = f"{span} {frame.along_name}"
        inside = (f"inside the tolerance zone of {', '.join(zones)}" if zones
                  else "where the auger cannot reach")
        if not obstacles:
            why = (f"{self.tools.secondary_label} {inside}, {where}, "
                   f"{depths((piece.lo[2], piece.hi[2]), top)}")
            return [Decision("secondary", f"trench zone {k}", "keyhole::zone_air_knife", why,
                             piece, "down")]
        groups = _merge_and_number(obstacles, self.rules.secondary.merge_distance_m, self.tally)
        names = ", ".join(n for g in groups for n in g.names)
        split = min(max(min(g.local.lo[2] for g in groups), piece.lo[2]), piece.hi[2])
        out = []
        around = piece.with_face(2, 0, split)
        if not around.is_degenerate(MIN_PIECE_M):
            out.append(Decision(
                "secondary", f"trench zone {k} / around", "keyhole::selp_around",
                f"{self.tools.secondary_label} around {names} over the target, {where}, "
                f"{depths((around.lo[2], around.hi[2]), top)} (SELP: {len(groups)} obstacle "
                "group(s) in the path)", around, "down"))
        beneath = piece.with_face(2, 1, split)
        if not beneath.is_degenerate(MIN_PIECE_M):
            out.append(Decision(
                "secondary", f"trench zone {k} / beneath", "keyhole::selp_beneath",
                f"{self.tools.secondary_label} beneath {names} toward the target, {where}, "
                f"{depths((beneath.lo[2], beneath.hi[2]), top)}", beneath, "down"))
        return out
