"""Tests of rex_bt.world.depth_ranges and the random worlds' depth options (issue 24)."""

from pathlib import Path

import pytest

from rex_bt.campaign.run import CampaignConfig, check_config
from rex_bt.cli import main
from rex_bt.errors import RexError
from rex_bt.world.depth_ranges import DepthRange, DepthRangeError, parse_depth_range
from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.units import IN_M
from rex_bt.world.worldgen import generate_world_text

SITE = DepthRange(60, 96)
TARGET = DepthRange(42, 78)


def test_a_range_reads_units_and_bare_feet() -> None:
    """`5ft-8ft`, `60in-96 in` and `5-8` are the same range, in whole inches."""
    assert parse_depth_range("5ft-8ft", "--site-depth") == SITE
    assert parse_depth_range("60in - 96 in", "--site-depth") == SITE
    assert parse_depth_range("5-8", "--site-depth") == SITE


@pytest.mark.parametrize(("text", "found"), [
    ("8ft-5ft", "found 96 in-60 in"), ("5ft", "found '5ft'"), ("5ft-8xx", "unknown length unit"),
    ("0ft-8ft", "above 0 and at most 100 ft, found '0ft-8ft'"),
])
def test_a_bad_range_names_the_option(text: str, found: str) -> None:
    """A backwards, single, unit-less or zero range is refused with the option's name."""
    with pytest.raises(DepthRangeError, match=f"^--site-depth: expected .*{found}"):
        parse_depth_range(text, "--site-depth")


@pytest.mark.parametrize("seed", range(20))
def test_random_depths_fall_in_their_ranges(seed: int) -> None:
    """Each world's site depth and target axis depth lie in the ranges, 6 in of soil below."""
    s = load_scenario_text(generate_world_text(seed, 2, site_depth=SITE, target_depth=TARGET))
    depth_in = s.site.depth_m / IN_M
    axis_in = -s.target.bounds.center[2] / IN_M
    assert SITE.min_in - 1e-6 <= depth_in <= SITE.max_in + 1e-6
    assert TARGET.min_in - 1e-6 <= axis_in <= TARGET.max_in + 1e-6
    assert depth_in + s.target.bounds.lo[2] / IN_M >= 6 - 1e-6


def test_ranges_change_nothing_when_not_given() -> None:
    """Without ranges the seed makes the world it always made; with them, a deeper one."""
    assert generate_world_text(41, 2, site_depth=None, target_depth=None) == \
        generate_world_text(41, 2)
    assert generate_world_text(41, 2, site_depth=SITE) != generate_world_text(41, 2)


def test_new_world_backwards_range_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    """`rex new-world --site-depth 8ft-5ft` is one line and exit status 2."""
    with pytest.raises(SystemExit) as stop:
        main(["new-world", "--seed", "1", "--site-depth", "8ft-5ft"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "min <= max" in err


def test_new_world_target_deeper_than_site_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    """A target range deeper than the 5 ft site is one line and exit status 2."""
    assert main(["new-world", "--seed", "1", "--target-depth", "3.5ft-6.5ft"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "found a site at most 60 in deep" in err


def test_campaign_refuses_a_target_range_deeper_than_its_sites(tmp_path: Path) -> None:
    """The campaign checks the ranges before it writes anything into OUT."""
    config = CampaignConfig(tmp_path / "out", random=3, site_depth=DepthRange(48, 60),
                            target_depth=TARGET)
    with pytest.raises(RexError, match=r"^--target-depth: expected targets that fit the site"):
        check_config(config)
    assert not (tmp_path / "out").exists()
    with pytest.raises(RexError, match="expected with --random N"):
        check_config(CampaignConfig(tmp_path / "out", worlds=tmp_path, site_depth=SITE))
