"""The recording's second review (issue 26) in headless Chromium: halts, cameras, markers, words."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from rex_bt.run.config import RunConfig
from rex_bt.run.runner import PAPER_EXAMPLE, run_scenario
from rex_bt.safety.faults import with_faults
from rex_bt.viz.chromium import chromium_path
from rex_bt.viz.recorder import Recorder
from rex_bt.world.scenario import load_scenario
from tests.test_viz_browser import recording  # noqa: F401  (the shared element recording)

playwright_sync = pytest.importorskip("playwright.sync_api")
pytestmark = [pytest.mark.browser,
              pytest.mark.skipif(chromium_path() is None, reason="needs Debian's Chromium")]
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
        "--disable-background-networking", "--disable-component-update", "--no-first-run",
        "--disable-sync"]
WORLDS = Path(__file__).resolve().parents[1] / "worlds"
# the camera in the site frame (three.js is Y-up: site (x, y, z) is (x, -z, y) back)
CAMERA_JS = """() => { const c = viewer.camera; c.updateMatrixWorld(true);
  const V = c.position.constructor, p = new V(), d = new V();
  c.getWorldPosition(p); c.getWorldDirection(d);
  const u = new V(0, 1, 0).applyQuaternion(c.getWorldQuaternion(new c.quaternion.constructor()));
  return {pos: [p.x, -p.z, p.y], dir: [d.x, -d.z, d.y], up: [u.x, -u.z, u.y]}; }"""


def _record(tmp: Path, world: Path, name: str, faults: tuple[str, ...] = (),
            **config: Any) -> tuple[Path, Any, Any]:
    scenario = load_scenario(world)
    if faults:
        scenario = with_faults(scenario, list(faults))
    recorder = Recorder()
    result = run_scenario(scenario, RunConfig(**config), listeners=[recorder])
    path = tmp / f"{name}.html"
    recorder.write(path, result, scenario.site)
    return path, result, scenario


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, Any, Any]]:
    """The issue's runs, recorded once: a Stop after a pause and a fault, a strike, the field."""
    tmp = tmp_path_factory.mktemp("review")
    return {
        "halted": _record(tmp, PAPER_EXAMPLE, "halted",
                          ("person@300s-400s", "primary_fault@900s", "stop@1500s")),
        "struck": _record(tmp, WORLDS / "strike_unseen_bar.yaml", "struck"),
        "field": _record(tmp, WORLDS / "rex_field.yaml", "field", rules="keyhole"),
        "ambiguous": _record(tmp, WORLDS / "twin_lines.yaml", "ambiguous"),
    }


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """One Chromium for the module."""
    with playwright_sync.sync_playwright() as pw:
        chromium = pw.chromium.launch(executable_path=chromium_path(), args=ARGS)
        yield chromium
        _PAGES.clear()
        chromium.close()


_PAGES: dict[Path, Any] = {}


def _open(browser: Any, path: Path, at: str = "0") -> Any:
    """The recording's one page in this module (loading 6 MB takes seconds), sought to `at`."""
    if path not in _PAGES:
        page = browser.new_page(viewport={"width": 1280, "height": 720})
        page.goto(path.as_uri() + "#t=" + at)
        page.wait_for_function("window.rexReplay !== undefined", timeout=30000)
        page.close = lambda: None  # kept open for the next test; the browser closes it
        _PAGES[path] = page
    page = _PAGES[path]
    page.evaluate(f"rexReplay.seek({float(at)}, false)")
    page.click("[data-camera='overview']")
    return page


def _fmt(t_s: float) -> str:
    s = round(t_s)
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


def test_halt_ends_the_recording_at_the_statistics_time(runs: dict[str, Any],
                                                        browser: Any) -> None:
    """After an operator Stop the clock ends at the statistics' time, the arm still after it."""
    path, result, _ = runs["halted"]
    page = _open(browser, path)
    page.keyboard.press("End")
    end = _fmt(result.stats.sim_time_s)
    assert page.text_content("#rex-clock").startswith(f"{end} / {end}")
    halt_a = page.evaluate("REX_DATA.replay.marks.filter(m => m.kind === 'halt')[0].a")
    assert page.evaluate("REX_DATA.duration") - halt_a < 8.0  # the stow, then the end hold
    page.close()


def test_nothing_shows_before_it_exists(recording: tuple[Path, float],  # noqa: F811
                                        browser: Any) -> None:
    """At t = 0 the trail, the closest approach and the believed target are not drawn."""
    page = _open(browser, recording[0], "0")
    page.wait_for_timeout(300)
    visible = page.evaluate("""(paths) => paths.map((p) => {
      const n = viewer.scene_tree.find(p.split('/').filter(s => s));
      let on = false; n.object.traverse(o => { if (o.visible && o.geometry) on = true; });
      return n.object.visible && on; })""",
        ["/meshcat/markers/trail", "/meshcat/markers/closest",
         "/meshcat/world_model/objects/gas_main"])
    assert visible == [False, False, False]
    assert "believed objects (0)" in page.text_content("#rex-state")
    page.close()


def test_strike_is_on_the_timeline_and_labelled(runs: dict[str, Any], browser: Any) -> None:
    """A strike has a mark on the timeline and a label in the scene naming the object and time."""
    path, result, _ = runs["struck"]
    page = _open(browser, path)
    page.keyboard.press("End")
    page.wait_for_timeout(200)
    marks = page.eval_on_selector_all("#rex-marks .m.ev.strike", "els => els.map(e => e.title)")
    assert len(marks) == 1 and "tie_bar" in marks[0]
    label = page.text_content(".rex-label.strike")
    assert "tie_bar" in label and _fmt(result.strike.at_s) in label
    assert page.is_visible(".rex-label.strike")
    page.close()


def test_closest_approach_is_drawn_over_the_earth_with_its_distance(
        recording: tuple[Path, float], browser: Any) -> None:  # noqa: F811
    """The closest-approach line skips the depth test and carries its distance in metres."""
    page = _open(browser, recording[0], "0")
    page.keyboard.press("End")
    page.wait_for_timeout(300)
    depth = page.evaluate("""() => { const out = [];
      viewer.scene_tree.find(['meshcat', 'markers', 'closest']).object.traverse(o => {
        if (o.material) out.push(o.material.depthTest); }); return out; }""")
    assert depth and not any(depth)
    label = page.text_content(".rex-label[data-path='/meshcat/markers/closest']")
    assert label.startswith("closest approach ") and label.endswith(" m")
    page.close()


def _field_camera(runs: dict[str, Any], browser: Any, name: str) -> tuple[dict[str, Any], float]:
    """The camera `name` at step 10 of the field case under keyhole (the tool deep)."""
    path, _, scenario = runs["field"]
    page = _open(browser, path)
    page.evaluate("rexReplay.seek(REX_DATA.replay.step_a[9], false)")
    page.click(f"[data-camera='{name}']")
    page.wait_for_timeout(200)
    return page.evaluate(CAMERA_JS), scenario.site.bounds.hi[2]


def test_side_camera_is_above_ground(runs: dict[str, Any], browser: Any) -> None:
    """The side camera stands above the ground's surface, not in the earth."""
    cam, ground = _field_camera(runs, browser, "side")
    assert cam["pos"][2] > ground


def test_follow_tool_stays_above_ground_with_the_tool_deep(runs: dict[str, Any],
                                                           browser: Any) -> None:
    """Following the tool deep in the keyhole trench, the camera stays above the ground."""
    path, _, scenario = runs["field"]
    page = _open(browser, path)
    ground = scenario.site.bounds.hi[2]
    lowest = []
    for k in range(8):  # through step 10 into step 11, where the air knife is deepest
        page.evaluate("a => rexReplay.seek(a, false)",
                      page.evaluate(f"REX_DATA.replay.step_a[9] + {k} * (REX_DATA.replay"
                                    ".step_a[10] - REX_DATA.replay.step_a[9]) / 7"))
        page.click("[data-camera='follow tool']")
        page.wait_for_timeout(100)
        lowest.append(page.evaluate(CAMERA_JS)["pos"][2])
    assert min(lowest) > ground, lowest


def test_top_camera_is_a_plan_view(runs: dict[str, Any], browser: Any) -> None:
    """Top looks straight down with the site's y axis up the screen (not turned 45 degrees)."""
    cam, _ = _field_camera(runs, browser, "top")
    assert cam["dir"][2] < -0.999
    assert abs(cam["up"][0]) < 0.01 and cam["up"][1] > 0.99


def test_path_enabled_feedback_agrees_with_its_status(recording: tuple[Path, float],  # noqa: F811
                                                      browser: Any) -> None:
    """Where "Primary enabled?" succeeds, its feedback names the primary path, not the last one."""
    page = _open(browser, recording[0])
    page.click(".rex-step[data-n='4']")  # the first primary step
    lines = page.eval_on_selector_all("#rex-feedback div", "els => els.map(e => e.textContent)")
    mine = [f for f in lines if f.startswith("Primary enabled? [SUCCESS]")]
    assert mine and all(f.endswith("path is primary") for f in mine), lines


def test_clicking_a_step_shows_its_running_nodes(recording: tuple[Path, float],  # noqa: F811
                                                 browser: Any) -> None:
    """A click on a step shows that tick's tree: a node of it is RUNNING at once."""
    page = _open(browser, recording[0])
    for n in (4, 6, 9):
        page.click(f".rex-step[data-n='{n}']")
        assert page.locator("g.rex-node[data-status='RUNNING']").count() > 0, n
    page.close()


def test_words_no_python_no_bare_ok_no_run_together(runs: dict[str, Any],
                                                    browser: Any) -> None:
    """No "None" anywhere, guards say "clear", and a pause reads "paused: a person ..."."""
    path, _, _ = runs["halted"]
    page = _open(browser, path)
    person = page.evaluate("REX_DATA.replay.marks.filter(m => m.kind === 'pause')[0].a")
    page.evaluate(f"rexReplay.seek({person}, false)")
    state = page.text_content("#rex-state")
    assert "paused: " in state and "paused a person" not in state
    for at in ("0", str(person), "1e9"):
        page.evaluate(f"rexReplay.seek({at}, false)")
        text = page.inner_text("body")
        assert "None" not in text, at
        rows = page.eval_on_selector_all("#rex-state dd", "els => els.map(e => e.textContent)")
        assert not any(r.endswith(": ok") for r in rows), rows
    page.close()


def test_command_under_way_is_never_stale(runs: dict[str, Any], browser: Any) -> None:
    """After the halt nothing is under way; at the secondary's step not the primary's command."""
    path, _, _ = runs["halted"]
    page = _open(browser, path)
    page.keyboard.press("End")
    state = page.inner_text("#rex-state")
    assert "command under way\n(none)" in state, state
    steps = page.evaluate("REX_DATA.steps.map(s => s.activity)")
    after_fault = steps.index("fault") + 1
    page.click(f".rex-step[data-n='{after_fault + 1}']")
    state = page.inner_text("#rex-state")
    assert "primary heading" not in state, state
    page.close()


def test_clock_counts_ticks_as_the_statistics_and_no_meshcat_bar(runs: dict[str, Any],
                                                                 browser: Any) -> None:
    """At the end the clock's tick is the statistics' tick count; meshcat's bar is hidden."""
    path, result, _ = runs["halted"]
    page = _open(browser, path)
    page.keyboard.press("End")
    ticks = result.stats.ticks
    assert f"tick {ticks} of {ticks}" in page.text_content("#rex-clock")
    assert not page.locator(".dg.main").first.is_visible()
    page.close()


VISIBLE_JS = """(p) => { const n = viewer.scene_tree.find(p.split('/').filter(s => s));
  let on = false; n.object.traverse(o => { if (o.geometry) { let v = true;
    for (let q = o; q; q = q.parent) v = v && q.visible; on = on || v; } }); return on; }"""


def test_danger_zone_and_person_show_while_the_perimeter_fault_holds(runs: dict[str, Any],
                                                                    browser: Any) -> None:
    """While a person is in the zone the zone and the person are drawn and labelled; not before."""
    path, _, _ = runs["halted"]
    page = _open(browser, path)
    assert not page.evaluate(VISIBLE_JS, "/meshcat/danger/zone")
    person = page.evaluate("REX_DATA.replay.marks.filter(m => m.kind === 'pause')[0].a")
    page.evaluate(f"rexReplay.seek({person} + 0.01, false)")
    page.wait_for_timeout(100)
    assert page.evaluate(VISIBLE_JS, "/meshcat/danger/zone")
    assert page.evaluate(VISIBLE_JS, "/meshcat/danger/person")
    assert page.text_content(".rex-label.danger") == "person in the danger zone"
    cleared = page.evaluate("REX_DATA.replay.marks.filter(m => m.kind === 'clear')[0].a")
    page.evaluate(f"rexReplay.seek({cleared} + 0.01, false)")
    page.wait_for_timeout(100)
    assert not page.evaluate(VISIBLE_JS, "/meshcat/danger/person")
    assert not page.is_visible(".rex-label.danger")


def test_a_marker_drawn_once_is_hidden_before_its_time(runs: dict[str, Any],
                                                       browser: Any) -> None:
    """The closest approach drawn by one pass only (the Stop run) does not show at t = 0."""
    path, _, _ = runs["halted"]
    page = _open(browser, path)
    page.wait_for_timeout(100)
    assert not page.evaluate(VISIBLE_JS, "/meshcat/markers/closest")
    page.evaluate("rexReplay.seek(1e9, false)")
    page.wait_for_timeout(100)
    assert page.evaluate(VISIBLE_JS, "/meshcat/markers/closest")


def test_the_legend_names_what_shows_now(runs: dict[str, Any], browser: Any) -> None:
    """At t = 0 the legend has soil and truth only; with a person in the zone, zone and person."""
    path, _, _ = runs["halted"]
    page = _open(browser, path)
    shown = lambda: page.eval_on_selector_all(  # noqa: E731
        "#rex-legend [data-key]",
        "els => els.filter(e => getComputedStyle(e).display !== 'none').map(e => e.dataset.key)")
    page.wait_for_timeout(200)
    assert shown() == ["soil", "truth"]
    person = page.evaluate("REX_DATA.replay.marks.filter(m => m.kind === 'pause')[0].a")
    page.evaluate(f"rexReplay.seek({person} + 0.01, false)")
    page.wait_for_function("!document.querySelector('#rex-legend [data-key=person]').hidden",
                           timeout=5000)
    assert {"danger", "person", "target", "trail"} <= set(shown())
    assert "strike" not in shown()


@pytest.mark.parametrize(("run", "row"), [("struck", "struck"), ("ambiguous", "evidence")])
def test_new_outcomes_and_their_evidence_show(runs: dict[str, Any], browser: Any, run: str,
                                             row: str) -> None:
    """A struck or ambiguous end is named on the timeline and, with its evidence, in the panel."""
    path, result, _ = runs[run]
    assert result.outcome == run
    page = _open(browser, path)
    page.evaluate("rexReplay.seek(1e9, false)")
    assert page.text_content("#rex-marks .m.ev.outcome") == run
    state = page.inner_text("#rex-state")
    assert f"outcome\n{run} - " in state, state
    assert f"\n{row}\n" in state, state
    if run == "struck":
        assert "tie_bar" in state
