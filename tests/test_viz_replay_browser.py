"""The recording's replay in headless Chromium: SVG tree, seeking, the Stop step, the scene."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from rex_bt.record.tree_data import tree_shape
from rex_bt.run.trees import create_rex_tree
from rex_bt.safety.guards import create_guards
from rex_bt.viz.chromium import chromium_path
from tests.test_viz_browser import EVENTS, recording  # noqa: F401  (the shared fixture)

playwright_sync = pytest.importorskip("playwright.sync_api")
pytestmark = [pytest.mark.browser,
              pytest.mark.skipif(chromium_path() is None, reason="needs Debian's Chromium")]
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
        "--disable-background-networking", "--disable-component-update", "--no-first-run",
        "--disable-sync"]
# the site's corners on screen: three.js world is Y-up, (x, y, z) of the site is (x, z, -y)
PROJECT_JS = """(corners) => {
  viewer.render && viewer.render();
  const cam = viewer.camera; cam.updateMatrixWorld(true);
  const V = cam.matrixWorldInverse.elements, P = cam.projectionMatrix.elements;
  const mul = (M, v) => [0, 1, 2, 3].map((r) => M[r] * v[0] + M[4 + r] * v[1] + M[8 + r] * v[2]
    + M[12 + r] * v[3]);
  const box = document.getElementById('meshcat-pane').getBoundingClientRect();
  return corners.map(([x, y, z]) => {
    const c = mul(P, mul(V, [x, z, -y, 1]));
    return [box.left + (c[0] / c[3] + 1) / 2 * box.width,
            box.top + (1 - c[1] / c[3]) / 2 * box.height, box.left, box.top, box.width, box.height];
  });
}"""


@pytest.fixture(scope="module")
def page(recording: tuple[Path, float]) -> Iterator[Any]:  # noqa: F811
    """The recording open in Chromium at 1280x720, paused at its start."""
    with playwright_sync.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium_path(), args=ARGS)
        tab = browser.new_page(viewport={"width": 1280, "height": 720})
        tab.goto(recording[0].as_uri() + "#t=0")
        tab.wait_for_function("window.rexReplay !== undefined", timeout=30000)
        yield tab
        browser.close()


def _statuses(page: Any) -> str:
    letters = {"RUNNING": "R", "SUCCESS": "S", "FAILURE": "F", "INVALID": "I"}
    got = page.eval_on_selector_all(
        "g.rex-node", "els => els.map(e => [+e.dataset.id, e.dataset.status])")
    return "".join(letters[s] for _, s in sorted(got))


def test_svg_has_one_node_per_tree_node(page: Any) -> None:
    """Every node of the tree the runner ticks is one SVG element with data-name."""
    shape = tree_shape(create_rex_tree(create_guards()))
    names = page.eval_on_selector_all("g.rex-node[data-status]",
                                      "els => els.map(e => e.dataset.name)")
    assert names == [n.name for n in shape]


def test_node_status_follows_the_run_tick_by_tick(page: Any) -> None:
    """Seeking to each tree change of the run shows exactly that tick's statuses."""
    changes = [e for e in EVENTS if e.kind == "tree_status"]
    snaps = page.evaluate("REX_DATA.replay.snaps.map(s => [s.tick, s.a])")
    at = {tick: a for tick, a in snaps}
    assert len(changes) > 50 and set(at) == {e.tick for e in changes}
    shown = []
    for event in changes[:: max(1, len(changes) // 25)]:
        page.evaluate(f"rexReplay.seek({at[event.tick]}, false)")
        shown.append(_statuses(page))
        assert shown[-1] == event.data["status"], f"tick {event.tick}"
    assert any("R" in s for s in shown) and any("F" in s for s in shown)


def test_clicking_a_step_seeks_to_it(page: Any) -> None:
    """A click on step 7 moves the clock to step 7's time and marks it."""
    page.evaluate("rexReplay.seek(0, false)")
    page.click(".rex-step[data-n='7']")
    a = page.evaluate("rexReplay.time")
    assert a == pytest.approx(page.evaluate("REX_DATA.replay.step_a[6]"), abs=1e-3)
    assert page.get_attribute(".rex-step.now", "data-n") == "7"
    assert "step 7 of" in page.text_content("#rex-clock")


def test_the_stop_step_gets_marked_at_the_end(page: Any) -> None:
    """At the end (End key), the last step, Stop, is the one marked; the clock reads the stats'."""
    page.keyboard.press("End")
    last = page.eval_on_selector_all(".rex-step", "els => els.length")
    assert page.get_attribute(".rex-step.now", "data-n") == str(last)
    assert "Stop" in page.text_content(".rex-step.now .head")
    page.keyboard.press("Home")
    page.keyboard.press("ArrowDown")  # steps 1 to 3 all start at t = 0, but each gets marked
    assert page.get_attribute(".rex-step.now", "data-n") in ("1", "2")


def test_camera_preset_frames_the_whole_site(page: Any, recording: tuple[Path, float]) -> None:  # noqa: F811
    """The overview puts all eight corners of the site inside the 3-D view."""
    from rex_bt.run.runner import PAPER_EXAMPLE
    from rex_bt.world.scenario import load_scenario

    site = load_scenario(PAPER_EXAMPLE).site.bounds
    corners = [[(site.hi if (c >> a) & 1 else site.lo)[a] for a in range(3)] for c in range(8)]
    page.click("[data-camera='overview']")
    page.wait_for_timeout(300)
    for x, y, left, top, w, h in page.evaluate(PROJECT_JS, corners):
        assert left <= x <= left + w and top <= y <= top + h, (x, y)


def test_pit_walls_are_opaque(page: Any, tmp_path: Path) -> None:
    """On a red sky, seen from the top at the end, no red pixel shows inside the site."""
    from PIL import Image

    from rex_bt.run.runner import PAPER_EXAMPLE
    from rex_bt.world.scenario import load_scenario

    page.keyboard.press("End")
    page.evaluate("['top_color', 'bottom_color'].forEach(p => "
                  "viewer.set_property(['Background'], p, [1, 0, 0]))")
    for red_things in ("markers", "robot"):  # the closest-approach line, the red cutter tip
        page.evaluate(f"viewer.set_property(['meshcat', '{red_things}'], 'visible', false)")
    page.evaluate("document.getElementById('rex-labels').hidden = true")  # the markers' words
    page.click("[data-camera='side']")  # the sky shows beside the site from here
    page.wait_for_timeout(500)
    page.screenshot(path=str(tmp_path / "sky.png"))
    sky = np.asarray(Image.open(tmp_path / "sky.png").convert("RGB")).astype(int)
    assert ((sky[..., 0] > 200) & (sky[..., 1] < 40)).sum() > 100  # the sky is red
    page.click("[data-camera='top']")
    page.wait_for_timeout(800)
    site = load_scenario(PAPER_EXAMPLE).site.bounds
    top = [[x, y, site.hi[2]] for x in (site.lo[0], site.hi[0]) for y in (site.lo[1], site.hi[1])]
    points = np.array([p[:2] for p in page.evaluate(PROJECT_JS, top)])
    shot = tmp_path / "red.png"
    page.screenshot(path=str(shot))
    rgb = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    (x0, y0), (x1, y1) = points.min(axis=0), points.max(axis=0)
    inset_x, inset_y = 0.04 * (x1 - x0), 0.04 * (y1 - y0)
    inside = rgb[int(y0 + inset_y):int(y1 - inset_y), int(x0 + inset_x):int(x1 - inset_x)]
    r, g, b = inside[..., 0], inside[..., 1], inside[..., 2]
    red = (r > 150) & (r > 2.2 * g) & (r > 2.2 * b)  # red sky, also blended through soil
    # a few single pixels leak at seams between the soil columns' meshes (13 of 80,000 seen);
    # a pit open to the sky, as before, shows thousands
    area = inside.shape[0] * inside.shape[1]
    assert area > 0 and red.sum() <= 5e-4 * area, f"{red.sum()} red pixels inside the site"
