"""The world's danger zone (issue 26): a margin around the site, with a default, checked."""

from __future__ import annotations

from pathlib import Path

import pytest

from rex_bt.cli import main
from rex_bt.world.scenario import DANGER_ZONE_MARGIN_M, load_scenario_text

WORLD = """name: t
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
%s
objects:
  - name: g
    role: target
    material: steel
    two_point: {from: [0, 3, 4], to: [5, 3, 4], section: [4 in, 4 in]}
"""


def test_the_zone_defaults_to_a_margin_around_the_site() -> None:
    """Without `danger_zone` the zone is the site's footprint widened by the default margin."""
    scenario = load_scenario_text(WORLD % "")
    zone, site = scenario.danger_zone, scenario.site.bounds
    assert zone.lo[0] == pytest.approx(site.lo[0] - DANGER_ZONE_MARGIN_M)
    assert zone.hi[1] == pytest.approx(site.hi[1] + DANGER_ZONE_MARGIN_M)
    assert zone.lo[2] == pytest.approx(site.hi[2])


def test_a_given_margin_is_in_the_file_unit() -> None:
    """`danger_zone: {margin: 6}` in a file in feet is 6 ft around the site."""
    scenario = load_scenario_text(WORLD % "danger_zone: {margin: 6}")
    assert scenario.danger_zone_margin_m == pytest.approx(6 * 0.3048)


@pytest.mark.parametrize("bad", ["{margin: -3}", "{margin: 1 km}", "{margin: 500 m}",
                                 "{width: 3}", "3"])
def test_a_bad_zone_is_one_line_and_exit_2(bad: str, tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    """A negative, unknown-unit, too large or misspelt zone: one line naming the field, exit 2."""
    path = tmp_path / "w.yaml"
    path.write_text(WORLD % f"danger_zone: {bad}")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "danger_zone" in err[0], err
