"""The recording and the live page render in real headless Chromium; no server is left behind."""

from __future__ import annotations

import argparse
import subprocess
from pathlib import Path

import numpy as np
import pytest

from rex_bt.commands.viz_options import ResultHolder, add_viz_arguments, viz_session
from rex_bt.record.events import Event
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import PAPER_EXAMPLE, run_scenario
from rex_bt.viz.chromium import INSTALL_HINT, chromium_path, screenshot
from rex_bt.viz.recorder import Recorder
from rex_bt.world.scenario import load_scenario

pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(chromium_path() is None,
                       reason=f"needs Debian's Chromium at /usr/bin/chromium ({INSTALL_HINT})"),
]
VIEW_FRACTION = 0.58  # the 3-D view's share of the page width (the panel is on the right)
EVENTS: list[Event] = []  # the recorded run's events, for the replay checks


def _pixels(png: Path) -> dict[str, int]:
    """Count pixels of the 3-D view near the soil, target and arm colours."""
    from PIL import Image

    rgb = np.asarray(Image.open(png).convert("RGB")).astype(int)
    view = rgb[:, : int(rgb.shape[1] * VIEW_FRACTION)]
    r, g, b = view[..., 0], view[..., 1], view[..., 2]
    return {
        "soil": int(((r > g) & (g > b) & (r - b > 45) & (r < 215) & (g < 0.8 * r)).sum()),
        "target": int(((g > r + 25) & (g > b + 25)).sum()),
        "arm": int(((r > 170) & (g > 110) & (b < 90) & (g > 0.6 * r)).sum()),
        # the mounted tool's blue head (the overview frames the site: the boom is above it)
        "tool": int(((b > r + 60) & (b > g + 40)).sum()),
        "colours": len(np.unique(view.reshape(-1, 3), axis=0)),
    }


@pytest.fixture(scope="session")  # shared with test_viz_replay_browser: one run, one page
def recording(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, float]:
    """The paper's example under element control, recorded to one HTML file."""
    scenario = load_scenario(PAPER_EXAMPLE)
    recorder = Recorder()
    result = run_scenario(scenario, RunConfig(strategy="element"),
                          listeners=[recorder, EVENTS.append])
    path = tmp_path_factory.mktemp("viz") / "paper_element.html"
    size = recorder.write(path, result, scenario.site)
    assert size < 15e6, f"the element recording is {size / 1e6:.1f} MB, over 15 MB"
    return path, recorder.time_map().duration_s


def test_recording_is_self_contained(recording: tuple[Path, float]) -> None:
    """No script, stylesheet or fetch leaves the file."""
    text = recording[0].read_text(encoding="utf-8")
    assert "<script src" not in text and "<link " not in text
    assert "http://127.0.0.1" not in text and "https://" not in text.split("<script>", 2)[0]


def test_recording_shows_soil_target_and_arm_and_plays(recording: tuple[Path, float],
                                                       tmp_path: Path) -> None:
    """Mid-excavation the view has soil, target and tool; two animation times look different."""
    path, duration = recording
    early = screenshot(f"{path.as_uri()}#t={0.35 * duration:.2f}", tmp_path / "early.png",
                       virtual_time_ms=1500)
    late = screenshot(f"{path.as_uri()}#t={0.75 * duration:.2f}", tmp_path / "late.png",
                      virtual_time_ms=1500)
    counts = _pixels(early)
    assert counts["colours"] > 500, counts
    assert counts["soil"] > 3000, counts
    assert counts["target"] > 50, counts  # the soil is opaque: only the uncovered target shows
    assert counts["tool"] > 2000, counts
    from PIL import Image

    a = np.asarray(Image.open(early).convert("RGB"))
    b = np.asarray(Image.open(late).convert("RGB"))
    changed = np.any(a != b, axis=2).mean()
    assert changed > 0.005, f"only {changed:.2%} of pixels differ"


def test_recording_animation_runs_under_virtual_time(recording: tuple[Path, float],
                                                     tmp_path: Path) -> None:
    """Without seeking, the page plays: shots after 0.5 s and 3 s of virtual time differ."""
    path, _ = recording
    from PIL import Image

    first = screenshot(path.as_uri(), tmp_path / "a.png", virtual_time_ms=500)
    later = screenshot(path.as_uri(), tmp_path / "b.png", virtual_time_ms=3000)
    a = np.asarray(Image.open(first).convert("RGB"))
    b = np.asarray(Image.open(later).convert("RGB"))
    assert np.any(a != b, axis=2).mean() > 0.001


def _servers() -> list[str]:
    done = subprocess.run(["pgrep", "-f", "rex_bt.viz.meshcat_server"], capture_output=True,
                          text=True, check=False)
    return done.stdout.split()


def test_live_page_renders_and_no_server_is_left(tmp_path: Path) -> None:
    """`--viz` serves the scene on 127.0.0.1 while the session holds; the server dies after."""
    before = set(_servers())
    parser = argparse.ArgumentParser()
    add_viz_arguments(parser)
    args = parser.parse_args(["--viz", "--speed", "1e9"])
    holder = ResultHolder()
    scenario = load_scenario(PAPER_EXAMPLE)
    with viz_session(args, holder) as listeners:
        holder.result = run_scenario(scenario, RunConfig(strategy="volume"), listeners=listeners)
        url = listeners[0].scene.sink.vis.url()  # type: ignore[attr-defined]
        assert url.startswith("http://127.0.0.1:")
        shot = screenshot(url, tmp_path / "live.png", virtual_time_ms=3000)
        assert set(_servers()) - before, "no meshcat server was running during the session"
    counts = _pixels(shot)
    assert counts["colours"] > 300, counts
    assert counts["soil"] > 3000, counts
    assert not set(_servers()) - before, "a meshcat server outlived the session"
