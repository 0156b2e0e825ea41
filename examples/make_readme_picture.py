"""Record the paper's example (element control) and screenshot it mid-excavation for the README.

    python examples/make_readme_picture.py [--out docs/paper_example.png] [--html FILE]

Needs Debian's Chromium (`apt-get install -y chromium`). The page is opened from file:// with
no network; `#t=` seeks the animation and `--virtual-time-budget` lets it settle.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from rex_bt.run.config import RunConfig
from rex_bt.run.runner import PAPER_EXAMPLE, run_scenario
from rex_bt.viz.chromium import screenshot
from rex_bt.viz.recorder import Recorder
from rex_bt.world.scenario import load_scenario

REPO = Path(__file__).resolve().parent.parent
MID_EXCAVATION = 0.4  # share of the animation at which the picture is taken


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(REPO / "docs" / "paper_example.png"))
    parser.add_argument("--html", default=None, help="keep the recording here too")
    parser.add_argument("--at", type=float, default=MID_EXCAVATION,
                        help="share of the animation, 0..1 (default %(default)s)")
    args = parser.parse_args()
    scenario = load_scenario(PAPER_EXAMPLE)
    recorder = Recorder()
    result = run_scenario(scenario, RunConfig(strategy="element"), listeners=[recorder])
    with tempfile.TemporaryDirectory() as tmp:
        html = Path(args.html) if args.html else Path(tmp) / "paper_example.html"
        size = recorder.write(html, result, scenario.site)
        at = args.at * recorder.time_map().duration_s
        png = screenshot(f"{html.resolve().as_uri()}#t={at:.2f}", args.out, width=1400,
                         height=800, virtual_time_ms=2000)
    print(f"{png} from a {size / 1e6:.1f} MB recording ({result.outcome}), at {at:.1f} s")


if __name__ == "__main__":
    main()
