"""Tests for robot.reach and `rex reach`: the paper site is workable from the designed placement."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from robot_fixtures import SITE, SITE_FT_M, arm

from robot.clearance import Box
from robot.model import RexArm
from robot.reach import reach_share

__all__ = ["arm"]
WORLD = Path(__file__).resolve().parent.parent / "worlds" / "paper_example.yaml"


@pytest.mark.parametrize("tool", ["primary", "secondary"])
def test_excavators_pointing_down_reach_the_paper_site(arm: RexArm, tool: str) -> None:
    """Pointing down, each excavator reaches at least 95 % of the 5 x 5 x 5 ft site."""
    assert reach_share(arm, SITE, tool, "down", resolution_m=0.2).share >= 0.95


def test_secondary_horizontal_reaches_the_target_depth(arm: RexArm) -> None:
    """Along +-x and +-y the air knife reaches the band around 4 ft depth across the site."""
    band = Box((0.0, 0.0, -1.35), (SITE_FT_M, SITE_FT_M, -1.1), "4ft")
    for heading in ("+x", "-x", "+y", "-y"):
        assert reach_share(arm, band, "secondary", heading, resolution_m=0.25).share >= 0.95


def test_far_away_site_is_reported_as_missed(arm: RexArm) -> None:
    """A site beyond the arm's reach has share 0 and every depth band missed."""
    far = Box((8.0, 0.0, -0.5), (9.0, 1.0, 0.0))
    share = reach_share(arm, far, "primary", "down", resolution_m=0.25)
    assert share.share == 0.0 and len(share.missed_bands) == len(share.bands)
    assert share.missed_bands[0].missed_bounds is not None


def test_reach_command_prints_json(capsys: pytest.CaptureFixture[str]) -> None:
    """`rex reach WORLD --json` prints one entry per tool and heading."""
    pytest.importorskip("rex_bt.world.scenario")
    from rex_bt.cli import main

    assert main(["reach", str(WORLD), "--json", "--resolution", "0.5"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["reach"]) == 11 and all(0.0 <= r["share"] <= 1.0 for r in out["reach"])
