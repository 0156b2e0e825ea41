"""The recording's page: meshcat's viewer (inlined) with a timeline under it, the panel beside.

The panel shows the tree as SVG boxes (Groot2-style: zoom, pan, search, history), the state at the
clock (enabled path, active domain, command, believed objects), the numbered steps and the
events. `replay.js` owns the clock and seeks meshcat's animation to it; `#t=SECONDS` in the URL
seeks there and pauses. Everything is inline: the file needs no network and no server.
"""

from __future__ import annotations

import html
import json
from dataclasses import dataclass
from importlib import resources
from typing import Any

from rex_bt.report.text import format_duration
from rex_bt.viz import palette
from rex_bt.viz.blackboard_keys import blackboard_keys
from rex_bt.viz.recording import VIEWER_JS, RecordingWindow
from rex_bt.viz.timeline import TimeMap

SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
CAMERAS = ("overview", "top", "side", "follow tool")


@dataclass(frozen=True)
class Panel:
    """What the panel shows, already formatted as text."""

    title: str
    steps: list[dict[str, object]]  # n, t_s, activity, region, reason, rule
    stats: str
    outcome: str


def asset(name: str) -> str:
    """A file shipped with `rex_bt.viz` (scripts, styles)."""
    return resources.files("rex_bt.viz").joinpath(name).read_text(encoding="utf-8")


def legend_html() -> str:
    """The colour key of the scene, from the palette the scene draws with (one span per key)."""
    return "".join(f'<span data-key="{k}"><i style="background:#{c:06x}"></i>{html.escape(n)}'
                   f'</span>' for k, n, c in palette.LEGEND)


def _steps_html(steps: list[dict[str, object]]) -> str:
    rows = []
    for s in steps:
        head = f"{s['n']}. {str(s['activity']).capitalize()}"
        if s.get("region"):
            head += f" - {s['region']}"
        when = format_duration(float(s["t_s"]))  # type: ignore[arg-type]
        rows.append(
            f'<div class="rex-step" data-n="{s["n"]}"><div class="head">{html.escape(head)}'
            f' <span class="rule">[t {when}, {html.escape(str(s["rule"]))}]</span>'
            f'</div><div class="why">{html.escape(str(s["reason"]))}</div></div>')
    return "\n".join(rows) or "<p>(no steps)</p>"


def _events_html(marks: list[dict[str, Any]]) -> str:
    rows = [f'<div class="rex-event {html.escape(str(m["kind"]))}">'
            f'{format_duration(float(m["t"]))} {html.escape(str(m["text"]))}</div>' for m in marks]
    return "\n".join(rows) or "<p>(none)</p>"


def _bar_html() -> str:
    speeds = "".join(f'<option value="{v:g}"{" selected" if v == 1.0 else ""}>{v:g}x</option>'
                     for v in SPEEDS)
    return (f'<div id="rex-bar"><button id="rex-play">play</button>'
            f'<select id="rex-speed" title="speed">{speeds}</select>'
            f'<label><input id="rex-loop" type="checkbox"> loop</label>'
            f'<span id="rex-clock"></span></div>'
            f'<div id="rex-marks"></div>'
            f'<input id="rex-slider" type="range" min="0" step="0.01" value="0">'
            f'<div id="rex-plots"></div>')


def _cameras_html() -> str:
    return ("".join(f'<button data-camera="{c}">{c}</button>' for c in CAMERAS)
            + '<label class="xray"><input id="rex-xray" type="checkbox"> x-ray soil</label>')


def render_page(window: RecordingWindow, panel: Panel, time_map: TimeMap,
                replay: dict[str, Any], camera: dict[str, Any] | None = None) -> str:
    """One self-contained HTML document: no network, no server."""
    data = {"sim": list(time_map.sim_s), "anim": list(time_map.anim_s),
            "duration": time_map.duration_s, "steps": panel.steps, "replay": replay,
            "camera": camera or {}, "blackboard": blackboard_keys()}
    data_js = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    viewer_js = VIEWER_JS.read_text(encoding="utf-8")
    scripts = "\n".join(f"<script>{asset(n)}</script>"
                        for n in ("tree_view.js", "node_info.js"))
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{html.escape(panel.title)}</title>
<style>{asset("replay.css")}</style></head>
<body>
<div id="rex-left">
<div id="rex-view"><div id="meshcat-pane"></div>
<div id="rex-cameras">{_cameras_html()}</div>
<div id="rex-legend">{legend_html()}</div></div>
<div id="rex-timeline">{_bar_html()}</div>
</div>
<div id="rex-panel">
<div id="rex-head"><h1>{html.escape(panel.title)}</h1><div>{html.escape(panel.outcome)}</div></div>
<div id="rex-tree-box"><div id="rex-tree"></div></div>
<div id="rex-feedback"></div>
<div id="rex-node-info" hidden></div>
<div id="rex-lower">
<div id="rex-now"><h2>At this time</h2><dl id="rex-state"></dl></div>
<div id="rex-steps-box"><h2>Steps</h2>
{_steps_html(panel.steps)}
<h2>Events</h2>
{_events_html(replay.get("marks", []))}
<h2>Statistics</h2>
<pre>{html.escape(panel.stats)}</pre></div>
</div>
</div>
<script>{viewer_js}</script>
{scripts}
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
const REX_DATA = {data_js};
{window.commands_js()}
{asset("camera.js")}
{asset("scene_labels.js")}
{asset("plots.js")}
{asset("replay.js")}
</script>
</body></html>
"""
