"""`Recorder`: a listener that turns a whole run into one offline HTML page (`rex run --html`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rex_bt.interface import TimedMotion
from rex_bt.record.event_kinds import HaltEvent, MotionEvent
from rex_bt.record.events import Event
from rex_bt.record.results import RunResult
from rex_bt.viz.listener import SceneListener
from rex_bt.viz.page import Panel, render_page
from rex_bt.viz.record_sink import RecordSink
from rex_bt.viz.replay_data import ReplayData
from rex_bt.viz.series import SeriesData
from rex_bt.viz.timeline import TimeMap

KEY_SPACING_S = 0.1  # at most ten arm keyframes per animation second


class Recorder(SceneListener):
    """Keeps the run's scene with its times; `html(result)` bakes and renders the page."""

    def __init__(self) -> None:
        self.sink = RecordSink()
        super().__init__(self.sink)
        self.motions: list[MotionEvent] = []
        self.last_t_s = 0.0
        self.replay = ReplayData()
        self.series = SeriesData()
        self._marked = False
        self._evidenced = False
        self._strikes: list[float] = []

    def __call__(self, event: Event) -> None:
        """Draw the event, and keep what the panel replays of it."""
        self.sink.tick = event.tick
        super().__call__(event)
        self.replay.take(event)
        self.series.take(event)
        if isinstance(event.payload, HaltEvent) and event.payload.arm_q is not None:
            self._cut_motions(event.t_s, event.payload.arm_q)

    def _cut_motions(self, t_s: float, q: tuple[float, ...]) -> None:
        """A halt stopped the arm at `q`: no motion under way plays on past `t_s`."""
        cut = []
        for event in self.motions:  # a command's passes were all sent ahead, with later starts
            if event.t0_s < t_s:
                cut.append(cut_motion(event, t_s, q) if t_s < event.end_s else event)
        self.motions = cut
        self.last_t_s = max([t_s, *(m.end_s for m in cut)])

    def _mark_motion(self, event: MotionEvent) -> None:
        """Markers wait for `html`: a later halt may cut the motion short (or drop it)."""

    def _strike(self, t_s: float) -> None:
        self._strikes.append(t_s)

    def _draw_markers(self, struck: str) -> None:
        """The trail, the closest approach and the strikes, in time order, once."""
        strikes = sorted(self._strikes)
        for event in self.motions:
            while strikes and strikes[0] < event.t0_s:
                self.markers.strike(strikes.pop(0), struck)
            SceneListener._mark_motion(self, event)
        for t_s in strikes:
            self.markers.strike(t_s, struck)

    def advance_to(self, t_s: float) -> None:
        """Remember how far the run got."""
        self.last_t_s = max(self.last_t_s, t_s)

    def play(self, motion: MotionEvent) -> None:
        """Keep the trajectory; its keyframes are chosen once the time map is known."""
        self.motions.append(motion)
        self.last_t_s = max(self.last_t_s, motion.end_s)

    def time_map(self) -> TimeMap:
        """The map from simulated to animation time for what has been recorded so far."""
        spans = [(m.t0_s, m.end_s) for m in self.motions]
        return TimeMap.build(spans, self.last_t_s, self.replay.beats())

    def html(self, result: RunResult | None = None, site: Any = None) -> str:
        """The page: the scene, its animation, and the panel (listing, statistics, tree)."""
        self.sink.tick = -1  # the arm's keyframes below belong to no tick's beat
        time_map = self.time_map()
        beat = self.replay.beat_of

        def anim(stamp: tuple[float, int]) -> float:
            return time_map(round(stamp[0], 6), beat(*stamp))  # on the beats' knots
        if not self._marked:
            self._marked = True
            strike = result.strike if result is not None else None
            self._draw_markers(strike.true_object or "buried object" if strike else
                               "buried object")
            for t_s, distance_m in self.markers.clearances:
                self.series.clearance(-1, t_s, distance_m)
        for event in self.motions:
            last = -1.0
            motion, t0_s = event.motion, event.t0_s
            n = len(motion.times_s)
            for i, (t, q) in enumerate(zip(motion.times_s, motion.q, strict=True)):
                a = time_map(t0_s + t)
                if i in (0, n - 1) or a - last >= KEY_SPACING_S:
                    self.scene.robot_pose(q, t0_s + t)
                    last = a
        self.sink.vis.set_animation(self.sink.bake(anim), play=True, repetitions=1)
        if result is not None and result.strike is not None:
            self.replay.name_strike(result.strike)
        if result is not None and not self._evidenced:
            from rex_bt.report import format_outcome

            self._evidenced = True
            self.replay.evidence(format_outcome(result).splitlines()[1:])
        replay = self.replay.as_json(time_map)
        replay["versions"] = self.sink.versions_json(anim)
        from rex_bt.viz.danger_view import legend_paths
        from rex_bt.viz.scene import safe_name

        target = self.scene.target_name
        replay["legend"] = legend_paths(self.scene.nodes, safe_name(target) if target else None)
        replay["series"] = self.series.as_json(lambda t_s, tick: anim((t_s, tick)))
        replay["labels"] = [{"a": round(anim((t_s, -1)), 4), "path": f"/meshcat/{path}",
                             "text": text, "pos": pos}
                            for t_s, path, text, pos in sorted(self.markers.labels)]
        return render_page(self.sink.window, self._panel(result, site), time_map, replay,
                           self.camera)

    def write(self, path: str | Path, result: RunResult | None = None, site: Any = None) -> int:
        """Write the page to `path`; its size [bytes]."""
        text = self.html(result, site)
        Path(path).write_text(text, encoding="utf-8")
        return len(text.encode("utf-8"))

    def _panel(self, result: RunResult | None, site: Any) -> Panel:
        steps: list[dict[str, object]] = [
            {"n": s.n, "t_s": s.t_s, "activity": s.activity, "region": s.region,
             "reason": s.reason, "rule": s.rule} for s in self.steps]
        if result is None:
            outcome = self.outcome or {}
            return Panel("REX run", steps, "(statistics not available)",
                         f"outcome: {outcome.get('outcome', '?')} - {outcome.get('reason', '')}")
        from rex_bt.report import format_outcome, format_stats

        title = f"REX run: {result.world}, strategy {result.strategy}, rulebook {result.rulebook}"
        return Panel(title, steps, format_stats(result, site), format_outcome(result))


def cut_motion(event: MotionEvent, t_s: float, q: tuple[float, ...]) -> MotionEvent:
    """`event`'s motion up to simulated time `t_s`, ending at the halt's pose `q`."""
    m, upto = event.motion, t_s - event.t0_s
    kept = [(t, qq) for t, qq in zip(m.times_s, m.q, strict=True) if t < upto]
    times = (*(t for t, _ in kept), upto)
    poses = (*(qq for _, qq in kept), tuple(q))
    return MotionEvent(TimedMotion(m.tool, upto, times, poses), event.t0_s, event.swept)
