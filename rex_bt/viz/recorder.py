"""`Recorder`: a listener that turns a whole run into one offline HTML page (`rex run --html`)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rex_bt.record.event_kinds import MotionEvent
from rex_bt.record.events import Event
from rex_bt.record.results import RunResult
from rex_bt.viz.listener import SceneListener
from rex_bt.viz.page import Panel, render_page
from rex_bt.viz.record_sink import RecordSink
from rex_bt.viz.replay_data import ReplayData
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

    def __call__(self, event: Event) -> None:
        """Draw the event, and keep what the panel replays of it."""
        super().__call__(event)
        self.replay.take(event)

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
        time_map = self.time_map()
        for event in self.motions:
            last = -1.0
            motion, t0_s = event.motion, event.t0_s
            n = len(motion.times_s)
            for i, (t, q) in enumerate(zip(motion.times_s, motion.q, strict=True)):
                a = time_map(t0_s + t)
                if i in (0, n - 1) or a - last >= KEY_SPACING_S:
                    self.scene.robot_pose(q, t0_s + t)
                    last = a
        self.sink.vis.set_animation(self.sink.bake(time_map), play=True, repetitions=1)
        replay = self.replay.as_json(time_map)
        replay["versions"] = self.sink.versions_json(time_map)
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
