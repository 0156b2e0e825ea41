"""The console's second review (issue 26) in headless Chromium: halts, Restart, speed, icon."""

from __future__ import annotations

import json
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import meshcat
import msgpack
import pytest

from rex_bt.console.app import ConsoleRun
from rex_bt.console.view import ConsoleView
from rex_bt.viz.recording import RecordingWindow
from tests.safety_fixtures import paper

playwright_sync = pytest.importorskip("playwright.sync_api")
CHROMIUM = Path("/usr/bin/chromium")
pytestmark = [pytest.mark.browser,
              pytest.mark.skipif(not CHROMIUM.exists(), reason="needs Debian's chromium")]
ARGS = ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--no-first-run"]


def _status(run: ConsoleRun, path: str, *, token: bool = True, post: bool = False) -> int:
    query = f"?token={run.token}" if token else ""
    request = urllib.request.Request(f"http://127.0.0.1:{run.port}{path}{query}",
                                     method="POST" if post else "GET")
    try:
        with urllib.request.urlopen(request) as resp:
            return int(resp.status)
    except urllib.error.HTTPError as err:
        return int(err.code)


def _state(run: ConsoleRun) -> dict[str, Any]:
    with urllib.request.urlopen(f"http://127.0.0.1:{run.port}/api/state?token={run.token}") as resp:
        return dict(json.load(resp))


@pytest.fixture(scope="module")
def console() -> Iterator[tuple[ConsoleRun, Any]]:
    """One console run launched held (`--paused`) at `--speed 600`, and one page on it."""
    view = ConsoleView(meshcat.Visualizer(window=RecordingWindow()))  # a 3-D view, no server
    run = ConsoleRun(paper(), speed=600.0, paused=True, listeners=(view,))
    run.start(0)
    with playwright_sync.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 720})
        page.goto(run.url)
        page.wait_for_function("document.querySelectorAll('g.rex-node').length > 40",
                               timeout=20000)
        try:
            yield run, page
        finally:
            browser.close()
            run.stop()


def test_speed_selector_shows_the_launch_speed(console: tuple[ConsoleRun, Any]) -> None:
    """Launched at 600x, the speed selector reads 600, not its default 60."""
    _, page = console
    page.wait_for_function("document.getElementById('speed').value === '600'", timeout=5000)


def test_icon_is_served_and_state_needs_token_or_cookie(console: tuple[ConsoleRun, Any]) -> None:
    """/favicon.ico is served; /api/state needs the token or the page's cookie, a POST the token."""
    run, page = console
    assert _status(run, "/favicon.ico", token=False) == 200
    assert _status(run, "/api/state", token=False) == 403
    assert page.request.get(f"http://127.0.0.1:{run.port}/api/state").status == 200
    assert page.request.post(f"http://127.0.0.1:{run.port}/api/start").status == 403


def test_halt_disables_pacing_and_resume_runs(console: tuple[ConsoleRun, Any]) -> None:
    """Halted: Pause/Tick/Stop/Start are off and refused, it reads "halted"; Resume runs it."""
    run, page = console
    page.click("#start")
    page.wait_for_function("+document.getElementById('tickno').textContent > 3", timeout=20000)
    page.click("#stop")
    page.wait_for_function("document.getElementById('status').textContent === 'halted'",
                           timeout=20000)
    for button in ("#pause", "#tick", "#stop", "#start"):
        assert page.is_disabled(button), button
    assert page.is_enabled("#resume")
    assert _status(run, "/api/pause", post=True) == 409
    assert _status(run, "/api/tick", post=True) == 409
    page.wait_for_timeout(600)
    assert page.text_content("#status") == "halted"
    page.click("#resume")
    page.wait_for_function("document.getElementById('status').textContent === 'running'",
                           timeout=20000)
    assert not _state(run)["held"]


def test_the_run_so_far_has_a_timeline_and_plots(console: tuple[ConsoleRun, Any]) -> None:
    """The console shows the marks and the four plots of the run so far; a click looks back."""
    _, page = console
    page.wait_for_function("document.querySelectorAll('#marks .m').length >= 1", timeout=20000)
    keys = page.eval_on_selector_all("#plots .rex-plot", "els => els.map(e => e.dataset.key)")
    assert keys == ["clearance_m", "gas_ppm", "removed_m3", "tool"]
    assert "scanner" in page.eval_on_selector_all("#marks .m", "els => els.map(e => e.textContent)")
    page.evaluate("""() => {  // in one turn: the plots are redrawn as the run goes on
      const svg = document.querySelector("#plots .rex-plot[data-key='tool'] svg");
      const r = svg.getBoundingClientRect();
      svg.dispatchEvent(new MouseEvent("click", {clientX: r.left + 2, clientY: r.top + 10,
                                                 bubbles: true})); }""")
    assert page.text_content("#lookback").startswith("at 0:00:")


def _sent(view: ConsoleView, path: list[str]) -> list[Any]:
    window = view.vis.window
    node = window._find(path)
    out = [msgpack.unpackb(c) for c in node.properties]
    if node.transform is not None:
        out.append(msgpack.unpackb(node.transform))
    return out


def test_the_view_has_camera_presets_x_ray_and_a_legend(console: tuple[ConsoleRun, Any]) -> None:
    """Top moves the scene under a camera above it; x-ray makes the soil see-through; a legend."""
    run, page = console
    view = next(v for v in run.listeners if isinstance(v, ConsoleView))
    page.click("#viewbar [data-camera='top']")
    page.wait_for_function("document.querySelector('#viewbar .on').dataset.camera === 'top'")
    page.wait_for_timeout(300)
    assert view.camera_mode == "top"
    top = view.camera["presets"]["top"]
    shift = [c for c in _sent(view, ["meshcat"]) if c["type"] == "set_transform"][-1]["matrix"]
    assert [round(-v, 4) for v in shift[12:15]] == [round(v, 4) for v in top["target"]]
    camera = [c for c in _sent(view, ["Cameras", "default", "rotated", "<object>"])
              if c.get("property") == "position"][-1]["value"]
    assert camera[1] > 1.0  # above the ground, looking down at the site
    page.check("#xray")
    page.wait_for_timeout(300)
    soil = [c for c in _sent(view, ["meshcat", "site", "soil"]) if c.get("property") == "color"]
    assert soil and soil[-1]["value"][3] < 1.0
    assert "soil" in page.text_content("#legend") and "target" in page.text_content("#legend")


def test_restart_keeps_the_launch_paused(console: tuple[ConsoleRun, Any]) -> None:
    """A console launched with --paused restarts held: nothing ticks until Start."""
    run, page = console
    page.click("#restart")
    page.wait_for_function("document.getElementById('reason').textContent.includes('not started')",
                           timeout=20000)
    page.wait_for_timeout(800)
    assert _state(run)["held"] and _state(run)["tick"] == 0
    assert sum(e.kind == "tick" for e in run.record.events) == 0
