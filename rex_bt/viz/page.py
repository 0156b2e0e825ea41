"""The recording's page: meshcat's viewer (inlined) on the left, the run's panel on the right.

The panel lists the numbered steps, the statistics and the tree. A small script reads the
viewer's animation clock, maps it back to simulated time through the recorded knots, and marks
the step under way; `#t=SECONDS` in the URL seeks the animation there and pauses it.
"""

from __future__ import annotations

import html
import json
from dataclasses import dataclass

from rex_bt.viz.recording import VIEWER_JS, RecordingWindow
from rex_bt.viz.timeline import TimeMap


@dataclass(frozen=True)
class Panel:
    """What the panel shows, already formatted as text."""

    title: str
    steps: list[dict[str, object]]  # n, t_s, activity, region, reason, rule, tree
    stats: str
    outcome: str


_STYLE = """
body { margin: 0; display: flex; font-family: sans-serif; background: #f4f4f4; }
#rex-view { position: relative; width: 66vw; height: 100vh; }
#meshcat-pane { width: 100%; height: 100vh; overflow: hidden; }
#rex-panel { width: 34vw; height: 100vh; overflow-y: auto; box-sizing: border-box;
  padding: 8px 10px; font-size: 12px; border-left: 1px solid #bbb; background: #fff; }
#rex-panel h1 { font-size: 15px; margin: 2px 0 4px; }
#rex-panel h2 { font-size: 13px; margin: 10px 0 4px; }
#rex-clock { font-family: monospace; font-size: 13px; margin: 4px 0; }
.rex-step { padding: 3px 5px; margin: 2px 0; border-left: 4px solid #ddd; }
.rex-step.now { background: #fff2c0; border-left-color: #e08000; }
.rex-step .head { font-weight: bold; }
.rex-step .why { color: #333; }
.rex-step .rule { color: #777; font-family: monospace; font-size: 11px; }
pre { font-size: 11px; background: #f7f7f7; padding: 4px; overflow-x: auto; margin: 0; }
.legend span { display: inline-block; margin-right: 8px; }
.legend i { display: inline-block; width: 10px; height: 10px; margin-right: 3px; }
"""

_SCRIPT = """
(function () {
  const D = REX_DATA;
  const steps = Array.from(document.querySelectorAll('.rex-step'));
  const clock = document.getElementById('rex-clock');
  const tree = document.getElementById('rex-tree');
  const slider = document.getElementById('rex-slider');
  slider.max = D.duration;
  function simOf(a) {
    const k = D.anim, s = D.sim;
    if (a <= k[0]) return s[0];
    for (let i = 1; i < k.length; i++) {
      if (a <= k[i]) {
        return s[i - 1] + (s[i] - s[i - 1]) * (a - k[i - 1]) / ((k[i] - k[i - 1]) || 1);
      }
    }
    return s[s.length - 1];
  }
  function fmt(t) {
    const m = Math.floor(t / 60);
    return m + ' min ' + (t - 60 * m).toFixed(0) + ' s';
  }
  let shown = -1, ended = false;
  function animTime() {
    const an = viewer.animator;
    return an.actions.reduce((acc, a) => Math.max(acc, a.time), 0);
  }
  function mark() {
    const an = viewer.animator;
    let a = animTime();
    if (!an.playing && an.actions.length && a === 0 && ended) a = D.duration;
    if (an.playing && a >= D.duration - 1e-3) ended = true;
    const t = simOf(a);
    let now = -1;
    for (let i = 0; i < D.steps.length; i++) if (D.steps[i].t_s <= t + 1e-6) now = i;
    if (now !== shown) {
      steps.forEach((el, i) => el.classList.toggle('now', i === now));
      if (now >= 0) {
        tree.textContent = D.steps[now].tree || D.final_tree;
        steps[now].scrollIntoView({block: 'nearest'});
      }
      shown = now;
    }
    clock.textContent = 'simulated time ' + fmt(t) + '   (animation ' + a.toFixed(1)
      + ' / ' + D.duration.toFixed(1) + ' s)';
    if (document.activeElement !== slider) slider.value = a;
  }
  // meshcat resets a finished animation to its start; hold the last frame instead
  const an = viewer.animator;
  const update = an.update.bind(an);
  an.update = function () {
    const was = an.playing;
    update();
    if (was && !an.playing) { ended = true; an.seek(D.duration); }
  };
  slider.addEventListener('input', () => {
    an.pause(); ended = false; an.seek(parseFloat(slider.value)); mark();
  });
  document.getElementById('rex-play').addEventListener('click', () => {
    if (an.playing) { an.pause(); return; }
    ended = false; if (animTime() >= D.duration - 1e-3) an.reset(); an.play();
  });
  const m = /t=([0-9.]+)/.exec(location.hash);
  if (m) { an.pause(); an.seek(parseFloat(m[1])); }
  setInterval(mark, 100);
  mark();
})();
"""


def _legend() -> str:
    from rex_bt.viz import palette as p

    items = [("soil", p.SOIL), ("target", p.TARGET), ("obstruction", p.OBSTRUCTION),
             ("operating domain", p.OPERATING), ("working domain", p.WORKING),
             ("truth (wireframe)", 0x888888)]
    return "".join(f'<span><i style="background:#{c:06x}"></i>{html.escape(n)}</span>'
                   for n, c in items)


def _steps_html(steps: list[dict[str, object]]) -> str:
    rows = []
    for s in steps:
        head = f"{s['n']}. {str(s['activity']).capitalize()}"
        if s.get("region"):
            head += f" - {s['region']}"
        minutes = float(s["t_s"]) / 60.0  # type: ignore[arg-type]
        rows.append(
            f'<div class="rex-step"><div class="head">{html.escape(head)}'
            f' <span class="rule">[t {minutes:.1f} min, {html.escape(str(s["rule"]))}]</span>'
            f'</div><div class="why">{html.escape(str(s["reason"]))}</div></div>')
    return "\n".join(rows) or "<p>(no steps)</p>"


def render_page(window: RecordingWindow, panel: Panel, time_map: TimeMap,
                final_tree: str) -> str:
    """One self-contained HTML document: no network, no server."""
    data = {"sim": list(time_map.sim_s), "anim": list(time_map.anim_s),
            "duration": time_map.duration_s, "steps": panel.steps, "final_tree": final_tree}
    data_js = json.dumps(data).replace("</", "<\\/")
    viewer_js = VIEWER_JS.read_text(encoding="utf-8")
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{html.escape(panel.title)}</title>
<style>{_STYLE}</style></head>
<body>
<div id="rex-view"><div id="meshcat-pane"></div></div>
<div id="rex-panel">
<h1>{html.escape(panel.title)}</h1>
<div>{html.escape(panel.outcome)}</div>
<div id="rex-clock"></div>
<div><button id="rex-play">play / pause</button>
<input id="rex-slider" type="range" min="0" step="0.01" value="0" style="width:60%"></div>
<div class="legend">{_legend()}</div>
<h2>Steps</h2>
{_steps_html(panel.steps)}
<h2>Statistics</h2>
<pre>{html.escape(panel.stats)}</pre>
<h2>Tree</h2>
<pre id="rex-tree">{html.escape(final_tree)}</pre>
</div>
<script>{viewer_js}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
const REX_DATA = {data_js};
{window.commands_js()}
{_SCRIPT}
</script>
</body></html>
"""
