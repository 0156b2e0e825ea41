"""The recording's tree and timeline as an operator reads them (issue 26), in headless Chromium."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from rex_bt.viz.chromium import chromium_path
from tests.test_viz_browser import recording  # noqa: F401  (the shared element recording)

playwright_sync = pytest.importorskip("playwright.sync_api")
pytestmark = [pytest.mark.browser,
              pytest.mark.skipif(chromium_path() is None, reason="needs Debian's Chromium")]
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
        "--disable-background-networking", "--disable-component-update", "--no-first-run",
        "--disable-sync"]
# per node: id, parent, shown, status, screen box of its rectangle and of its label
NODES_JS = """() => Array.from(document.querySelectorAll('#rex-tree g.rex-node')).map(g => {
  const r = g.querySelector('rect').getBoundingClientRect();
  const t = g.querySelector('text').getBoundingClientRect();
  return {id: +g.dataset.id, name: g.dataset.name, shown: g.style.display !== 'none',
          status: g.dataset.status, y: r.top, h: t.height}; })"""


@pytest.fixture(scope="module")
def page(recording: tuple[Path, float]) -> Iterator[Any]:  # noqa: F811
    """The element recording open at 1280x720, at the start of step 6 (primary under way)."""
    with playwright_sync.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium_path(), args=ARGS)
        tab = browser.new_page(viewport={"width": 1280, "height": 720})
        tab.goto(recording[0].as_uri() + "#t=0")
        tab.wait_for_function("window.rexReplay !== undefined", timeout=30000)
        tab.click(".rex-step[data-n='6']")
        yield tab
        browser.close()


def _parents(page: Any) -> list[int]:
    return [int(n["p"]) for n in page.evaluate("REX_DATA.replay.shape")]


def test_labels_are_readable_at_the_default_zoom(page: Any) -> None:
    """At the default zoom every shown label of the tree is at least 11 px tall on screen."""
    shown = [n for n in page.evaluate(NODES_JS) if n["shown"]]
    assert len(shown) > 10
    assert min(n["h"] for n in shown) >= 11, min(shown, key=lambda n: n["h"])


def test_zoom_pan_and_fit(page: Any) -> None:
    """+ zooms in, a drag pans, fit puts the whole open tree inside the box, 1:1 comes back."""
    zoom = lambda: float(page.get_attribute("#rex-tree", "data-zoom"))  # noqa: E731
    before = zoom()
    page.click(".rex-tree-tools [data-z='in']")
    assert zoom() > before
    world = lambda: page.get_attribute("#rex-tree g.rex-world", "transform")  # noqa: E731
    start = world()
    box = page.locator("#rex-tree svg").bounding_box()
    page.mouse.move(box["x"] + 100, box["y"] + 100)
    page.mouse.down()
    page.mouse.move(box["x"] + 160, box["y"] + 140)
    page.mouse.up()
    assert world() != start
    page.click(".rex-tree-tools [data-z='fit']")
    inner = page.evaluate("document.querySelector('#rex-tree g.rex-world').getBoundingClientRect()"
                          ".toJSON()")
    assert inner["top"] >= box["y"] - 1 and inner["bottom"] <= box["y"] + box["height"] + 1
    page.click(".rex-tree-tools [data-z='one']")
    assert zoom() == 1.0


def test_idle_subtrees_off_the_running_path_are_collapsed(page: Any) -> None:
    """Children of an idle subtree off the running path are hidden; every RUNNING node shows."""
    page.click(".rex-step[data-n='6']")
    nodes = {n["id"]: n for n in page.evaluate(NODES_JS)}
    parents = _parents(page)
    kids: dict[int, list[int]] = {}
    for i, p in enumerate(parents):
        kids.setdefault(p, []).append(i)

    def idle(i: int) -> bool:
        return nodes[i]["status"] == "INVALID" and all(idle(k) for k in kids.get(i, []))

    folded = [i for i in kids if i >= 0 and idle(i) and nodes[i]["shown"]]
    assert folded, "no idle subtree at step 6"
    for i in folded:
        assert not any(nodes[k]["shown"] for k in kids[i]), nodes[i]["name"]
    assert all(n["shown"] for n in nodes.values() if n["status"] == "RUNNING")


def test_children_are_drawn_in_tick_order(page: Any) -> None:
    """Under every parent the shown children go top to bottom in the order they are ticked."""
    nodes = {n["id"]: n for n in page.evaluate(NODES_JS)}
    parents = _parents(page)
    for p in set(parents) - {-1}:
        ys = [nodes[i]["y"] for i in range(len(parents)) if parents[i] == p and nodes[i]["shown"]]
        assert ys == sorted(ys) and len(set(ys)) == len(ys), nodes[p]["name"]
    guards = [n for n in nodes.values() if parents[n["id"]] == 1]
    assert min(guards, key=lambda n: n["y"])["name"] == "Read sensors"  # the first guard on top


def test_search_finds_and_opens_the_way(page: Any) -> None:
    """Searching a name marks every node of that name and shows it, opening collapsed parents."""
    page.fill(".rex-tree-search", "retry secondary")
    found = page.eval_on_selector_all("#rex-tree g.rex-node.match",
                                      "els => els.map(e => [e.dataset.name, e.style.display])")
    assert found and all("retry secondary" in n.lower() and d != "none" for n, d in found)
    page.fill(".rex-tree-search", "")


def test_a_node_shows_its_history_and_blackboard_keys(page: Any) -> None:
    """Clicking Evaluate primary lists its blackboard keys and when it succeeded; a line seeks."""
    page.click(".rex-step[data-n='6']")
    node = page.evaluate("""() => { const g = Array.from(document.querySelectorAll(
      "#rex-tree g.rex-node[data-name='Evaluate primary']")).find(e => e.style.display !== 'none');
      rexReplay.tree.show(+g.dataset.id); return g.dataset.id; }""")
    page.click(f"#rex-tree g.rex-node[data-id='{node}'] text")
    info = page.locator("#rex-node-info")
    assert "decision" in info.locator(".reads").text_content()
    assert "path" in info.locator(".writes").text_content()
    lines = info.locator(".rex-hist.S")
    assert lines.count() >= 2
    a = float(lines.nth(1).get_attribute("data-a"))
    lines.nth(1).click()
    assert page.evaluate("rexReplay.time") == pytest.approx(a, abs=1e-3)


def test_the_feedback_box_shows_all_its_lines(page: Any) -> None:
    """At a primary step the feedback box holds all of its lines without scrolling."""
    page.click(".rex-step[data-n='6']")
    lines, scroll, client = page.evaluate("(() => { const b = document.getElementById("
                                          "'rex-feedback'); return [b.children.length, "
                                          "b.scrollHeight, b.clientHeight]; })()")
    assert lines > 8 and scroll <= client + 1, (lines, scroll, client)


def _overlaps(boxes: list[dict[str, float]]) -> list[tuple[int, int]]:
    out = []
    for i, a in enumerate(boxes):
        for j, b in enumerate(boxes[:i]):
            if (a["left"] < b["right"] - 0.5 and b["left"] < a["right"] - 0.5
                    and a["top"] < b["bottom"] - 0.5 and b["top"] < a["bottom"] - 0.5):
                out.append((j, i))
    return out


def test_timeline_labels_do_not_overlap_and_events_are_labelled(page: Any) -> None:
    """No two step labels overlap (steps 1-3 share t = 0); every event mark has a word."""
    steps = page.eval_on_selector_all("#rex-marks .m.step",
                                      "els => els.map(e => e.getBoundingClientRect().toJSON())")
    assert not _overlaps(steps)
    events = page.eval_on_selector_all("#rex-marks .m.ev", "els => els.map(e => "
                                       "[e.textContent, e.getBoundingClientRect().toJSON()])")
    assert events and all(text.strip() for text, _ in events)
    assert not _overlaps([box for _, box in events])


def test_plots_follow_the_clock_and_a_click_seeks(page: Any) -> None:
    """The clearance, gas, volume and tool plots read the clock's values; a click seeks there."""
    keys = page.eval_on_selector_all("#rex-plots .rex-plot", "els => els.map(e => e.dataset.key)")
    assert keys == ["clearance_m", "gas_ppm", "removed_m3", "tool"]
    page.click(".rex-step[data-n='6']")
    label = lambda key: page.text_content(f".rex-plot[data-key='{key}'] .rex-plot-label")  # noqa: E731
    assert label("tool") == "tool in use: primary"
    assert label("gas_ppm") == "gas: 0 ppm"
    page.keyboard.press("End")
    assert float(label("removed_m3").split(": ")[1].split()[0]) > 0.5
    svg = page.locator(".rex-plot[data-key='removed_m3'] svg").bounding_box()
    page.mouse.click(svg["x"] + svg["width"] / 2, svg["y"] + svg["height"] / 2)
    duration = page.evaluate("REX_DATA.duration")
    assert page.evaluate("rexReplay.time") == pytest.approx(duration / 2, rel=0.02)
    cursor = page.get_attribute(".rex-plot[data-key='removed_m3'] line", "x1")
    assert float(cursor) == pytest.approx(500, abs=10)
