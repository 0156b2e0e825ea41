"""Input limits: regular files under a size cap, bounded YAML, soil-grid/element/truck limits."""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

import pytest

from rex_bt.cli import main
from rex_bt.errors import RulebookError, WorldFileError
from rex_bt.knowledge.rulebook import load_rulebook, parse_rulebook, shipped_names
from rex_bt.world.input_files import MAX_WORLD_BYTES, MAX_YAML_NODES
from rex_bt.world.input_limits import (
    MAX_ELEMENTS,
    MAX_SOIL_CELLS,
    element_count,
    soil_cells,
    truck_boxes,
)
from rex_bt.world.scenario import load_scenario, load_scenario_text
from rex_bt.world.worldgen import generate_world_text

REPO = Path(__file__).resolve().parents[1]
WORLDS = REPO / "worlds"
PAPER = (WORLDS / "paper_example.yaml").read_text()
PAPER_RULES = (REPO / "rex_bt" / "knowledge" / "paper1985.yaml").read_text()
SMALL = """units: ft
site: {length_x: 5, width_y: 5, depth: 5}
objects:
  - {name: t, role: target, material: steel, two_point: {from: [0, 3, 4], to: [5, 3, 4],
     section: [4 in, 4 in]}}
"""


def _rex(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def _refused(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    """Run `rex argv`; assert exit 2 with one stderr line and nothing on stdout; return it."""
    status, out, err = _rex(capsys, *argv)
    assert (status, out) == (2, ""), err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


@pytest.mark.parametrize("argv", [
    ("validate", "{}"), ("run", "--rules", "{}"), ("report", "{}"), ("reach", "{}"),
])
@pytest.mark.parametrize("special", ["/dev/zero", "/dev/urandom", "fifo", "dir"])
def test_special_files_are_refused_at_once(capsys: pytest.CaptureFixture[str], tmp_path: Path,
                                           argv: tuple[str, ...], special: str) -> None:
    """Devices, FIFOs and directories are refused by type, in well under a second, never read."""
    path = special
    if special == "fifo":
        path = str(tmp_path / "pipe")
        os.mkfifo(path)
    elif special == "dir":
        path = str(tmp_path)
    main(["validate", str(WORLDS / "paper_example.yaml")])  # imports done before the clock
    capsys.readouterr()
    start = time.monotonic()
    err = _refused(capsys, *(a.format(path) for a in argv))
    assert time.monotonic() - start < 2.0  # reading /dev/zero would fill memory; a FIFO would hang
    kinds = {"fifo": "FIFO", "dir": "a directory"}
    assert kinds.get(special, "character device") in err


def test_oversized_world_is_refused_by_its_size(capsys: pytest.CaptureFixture[str],
                                                tmp_path: Path) -> None:
    """A world of mostly comment past the 4 MB cap is refused from its size alone."""
    big = tmp_path / "big.yaml"
    big.write_text(SMALL + "#" * (MAX_WORLD_BYTES + 1))
    start = time.monotonic()
    err = _refused(capsys, "validate", str(big))
    assert time.monotonic() - start < 1.0
    assert "of at most 4 MB, found 4.0 MB" in err


@pytest.mark.parametrize("text", [
    "site: [" + "1, " * 1_000_000 + "]\n",  # a million items (well past the node limit)
    "site: " + "[" * 100_000 + "\n",  # flow nesting past libyaml's own limit
    "site:\n" + "".join("  " * i + "- \n" for i in range(200)),  # block nesting
])
def test_yaml_bombs_are_refused_while_parsing(text: str) -> None:
    """Too many nodes or too deep nesting is refused while parsing, in well under a second."""
    start = time.process_time()
    with pytest.raises(WorldFileError, match=r"YAML nodes|nested deeper"):
        load_scenario_text(text, "bomb.yaml")
    assert time.process_time() - start < 1.0


def test_alias_bomb_is_refused() -> None:
    """Aliases that multiply a small file into millions of nodes are refused, not expanded."""
    lines = ["a: &a [1, 2]"] + [
        f"{chr(98 + i)}: &{chr(98 + i)} [" + ", ".join([f"*{chr(97 + i)}"] * 9) + "]"
        for i in range(8)
    ]
    with pytest.raises(WorldFileError, match="too many or too deeply nested"):
        load_scenario_text("\n".join(lines) + "\n", "aliases.yaml")


def test_node_limit_leaves_room_for_real_worlds() -> None:
    """A random world with 20 obstructions uses under a twentieth of the node limit."""
    import yaml

    text = generate_world_text(3, obstructions=20, site_ft=(15.0, 15.0, 6.0))
    nodes = sum(isinstance(e, yaml.NodeEvent) for e in yaml.parse(text))
    assert 100 < nodes < MAX_YAML_NODES / 20


def test_shipped_and_random_worlds_are_within_the_limits() -> None:
    """Every shipped world and random worlds (5 ft to 15 ft sites) pass, with room to spare."""
    scenarios = [load_scenario(p) for p in sorted(WORLDS.glob("*.yaml"))]
    scenarios += [load_scenario_text(generate_world_text(seed, site_ft=(size, size, size)))
                  for seed, size in ((0, 5.0), (1, 10.0), (2, 15.0))]
    for s in scenarios:
        assert soil_cells(s.site, s.soil_resolution_m) < MAX_SOIL_CELLS / 3
        for spec in (s.tools.primary, s.tools.secondary):
            assert element_count(s.site, spec) < MAX_ELEMENTS / 2


def test_soil_grid_limit_names_the_grid_and_the_cure() -> None:
    """A 1 mm grid on a 5 ft site is refused at once, naming cells, limit, grid and site."""
    start = time.monotonic()
    with pytest.raises(WorldFileError) as caught:
        load_scenario_text(SMALL + "soil_resolution: 1 mm\n", "fine.yaml")
    assert time.monotonic() - start < 1.0
    assert str(caught.value) == (
        "fine.yaml:6: soil_resolution: expected a soil grid of at most 2.0e7 cells (use a coarser "
        "grid or a smaller site), found 3.5e9 cells (grid 0.039 in on a 5 ft x 5 ft x 5 ft site)"
    )


def test_huge_site_is_refused_by_its_grid() -> None:
    """A 1000 ft site at the default 1 in grid is refused (1.7e12 cells), not allocated."""
    text = SMALL.replace("{length_x: 5, width_y: 5, depth: 5}",
                         "{length_x: 1000, width_y: 1000, depth: 5}")
    with pytest.raises(WorldFileError, match=r"soil_resolution: .* found 8\.6e9 cells"):
        load_scenario_text(text, "huge.yaml")


def test_tiny_element_is_refused() -> None:
    """A 1 mm air knife element is refused by the element count, naming the tool's field."""
    text = SMALL + "tools: {secondary: {reach: [1 mm, 1 mm, 1 mm]}}\n"
    with pytest.raises(WorldFileError, match=r"tools\.secondary\.reach: expected an element whose "
                       r"site holds at most 2\.0e5 of them .* found 3\.5e9 elements"):
        load_scenario_text(text, "tiny.yaml")


@pytest.mark.parametrize("truck", ["{x: 0}", "{x: -0.5 m}", "{x: -0.9 m, yaw: 45 deg}",
                                   "{x: 2.5, y: -0.4 m, yaw: 90 deg}"])
def test_truck_on_or_against_the_site_is_refused(truck: str) -> None:
    """A truck whose body is over, or too close to, the site is refused, saying why."""
    with pytest.raises(WorldFileError, match=r"truck: expected the truck's body .* off the site "
                       r"\(half the scanner head, so that the head can sweep the site's edge\)"):
        load_scenario_text(SMALL + f"truck: {truck}\n", "truck.yaml")


def test_truck_far_enough_is_accepted() -> None:
    """The paper's placement (0.4 m clear) and one off the +y side facing -y are accepted."""
    load_scenario_text(SMALL + "truck: {x: -0.9 m}\n", "ok.yaml")
    load_scenario_text(SMALL + "truck: {x: 2.5, y: 5 ft, yaw: -90 deg}\n".replace(
        "y: 5 ft", "y: 2.5 m"), "ok.yaml")


def test_truck_clearance_reads_the_arm_urdf() -> None:
    """The truck check finds the URDF's truck boxes; a missing URDF would skip it silently."""
    assert len(truck_boxes()) >= 2


def _rules(old: str, new: str) -> str:
    assert old in PAPER_RULES, old
    return PAPER_RULES.replace(old, new, 1)


@pytest.mark.parametrize(("old", "new", "message"), [
    ("gas_alarm_ppm: 1000", "gas_alarm_ppm: .nan",
     "health.gas_alarm_ppm: expected a finite number above 0 and at most 1000000, found the float "
     "nan"),
    ("gas_alarm_ppm: 1000", "gas_alarm_ppm: .inf", "found the float inf"),
    ("gas_alarm_ppm: 1000", "gas_alarm_ppm: 0", "found the int 0"),
    ("gas_alarm_ppm: 1000", "gas_alarm_ppm: '1000'", "found the string '1000'"),
    ("clearance: 6 ", "clearance: -6 ", "corners.clearance: expected a length from 0 to 100 m, "
     "found -6 in"),
    ("clearance: 6 ", "clearance: .nan ", "corners.clearance: expected a length with a unit"),
    ("max_depth: 36", "max_depth: 1e9", "top_slice.max_depth: expected a length from 0 to 100 m"),
    ("scans_before_top_slice: 2 ", "scans_before_top_slice: 2.5 ",
     "scan.scans_before_top_slice: expected a whole number from 0 to 100, found the float 2.5"),
    ("scans_before_top_slice: 2 ", "scans_before_top_slice: 10000000 ", "from 0 to 100"),
    ("units: in", "units: furlong", ":5: units: expected one of m, cm, mm, in, ft, found "
     "'furlong'"),
    ("order: [origin, along_target]", "order: [origin, origin]", "a list of distinct corners"),
    ("width: 0 ", "width: [0] ", "tolerance_zone.width: expected a length with a unit"),
    ("scan:", "sacn:", "found unknown key 'sacn'"),
])
def test_every_rulebook_number_is_finite_and_in_range(old: str, new: str, message: str) -> None:
    """A NaN, infinite, negative, huge, mistyped or unit-less rulebook value is one clear error."""
    with pytest.raises(RulebookError) as caught:
        parse_rulebook(_rules(old, new), "bad.yaml")
    text = str(caught.value)
    assert text.startswith("bad.yaml") and message in text and "\n" not in text


def test_nan_gas_alarm_cannot_switch_the_guard_off(capsys: pytest.CaptureFixture[str],
                                                   tmp_path: Path) -> None:
    """`rex run --rules nan-alarm --fault gas@600s` is refused (exit 2), never `exposed`."""
    rules = tmp_path / "nan.yaml"
    rules.write_text(_rules("gas_alarm_ppm: 1000", "gas_alarm_ppm: .nan"))
    err = _refused(capsys, "run", "--rules", str(rules), "--fault", "gas@600s")
    assert "gas_alarm_ppm" in err


def test_shipped_rulebooks_are_discovered_and_named_in_errors(
        capsys: pytest.CaptureFixture[str]) -> None:
    """The shipped names come from the knowledge folder; a wrong name lists them."""
    names = shipped_names()
    assert names[0] == "paper1985" and {"improved", "modern_18in"} <= set(names)
    for name in names:
        assert math.isfinite(load_rulebook(name).health.gas_alarm_ppm)
    err = _refused(capsys, "run", "--rules", "nope")
    assert f"({', '.join(names)})" in err


def test_rules_help_lists_the_shipped_names(capsys: pytest.CaptureFixture[str]) -> None:
    """`rex run --help` names every shipped rulebook."""
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert all(name in out for name in shipped_names())


@pytest.mark.parametrize(("old", "new", "field", "expected"), [
    ("tool_change: 90 s", "tool_change: 1e300 s", "tools.tool_change", "from 0 to 3600 s"),
    ("rate: 0.003 m3/s", "rate: 1e-300 m3/s", "tools.primary.rate", "from 1e-05 to 1 m3/s"),
    ("rate: 0.0005 m3/s", "rate: 5 m3/s", "tools.secondary.rate", "from 1e-05 to 1 m3/s"),
    ("tools:  ", "tools:\n  scanner: {sweep_speed: 1e-300 m/s}\n ", "tools.scanner.sweep_speed",
     "from 0.001 to 10 m/s"),
    ("truck: {x: -0.9 m", "truck: {x: -1e300 m", "truck", "a truck within 100 ft of the site"),
])
def test_tool_rates_times_and_the_truck_have_a_physical_range(
    old: str, new: str, field: str, expected: str,
) -> None:
    """Numbers that used to spin a run to its tick limit (or overflow) are refused at load."""
    assert old in PAPER
    with pytest.raises(WorldFileError) as err:
        load_scenario_text(PAPER.replace(old, new, 1), "w.yaml")
    assert err.value.field == field and expected in err.value.expected


@pytest.mark.parametrize(("old", "new", "field"), [
    ("from: [2.5, 0, 2.5]", "from: [2.5, -1.0e+308, 2.5]", "objects[1]"),
    ("from: [0, 3, 4]", "from: [-101, 3, 4]", "objects[0]"),
])
def test_an_object_reaches_at_most_100_ft_outside_the_site(old: str, new: str,
                                                          field: str) -> None:
    """A pipe running to -1e308 ft (which overflowed the soil grid's indices) is refused."""
    assert old in PAPER
    with pytest.raises(WorldFileError) as err:
        load_scenario_text(PAPER.replace(old, new, 1), "w.yaml")
    assert err.value.field == field
    assert err.value.expected == "an extent reaching at most 100 ft outside the site"


def test_a_map_only_record_reaches_at_most_100_ft_outside_the_site() -> None:
    """A map-only record is held to the same reach as an object."""
    record = ("map_only:\n  - {name: old, material: plastic, uncertainty: 2 in,\n"
              "     two_point: {from: [-1.0e+300, 1, 2], to: [5, 1, 2], section: [4 in, 4 in]}}\n")
    with pytest.raises(WorldFileError) as err:
        load_scenario_text(PAPER + record, "w.yaml")
    assert err.value.field == "map_only[0]"


@pytest.mark.parametrize(("old", "new", "field", "expected"), [
    ("{length_x: 5, width_y: 5, depth: 5}", "{length_x: 5, width_y: 5, depth: 1e300}",
     "site.depth", "a site side of at most 1000 ft"),
    ("reach: [1 ft, 1 ft, 6 in]", "reach: [11 ft, 1 ft, 6 in]", "tools.primary.reach[0]",
     "an element side of at most 10 ft"),
])
def test_a_site_and_an_element_have_a_largest_size(old: str, new: str, field: str,
                                                   expected: str) -> None:
    """A 1e300 ft site (whose grid's cell volume overflowed) or an 11 ft element is refused."""
    assert old in PAPER
    with pytest.raises(WorldFileError) as err:
        load_scenario_text(PAPER.replace(old, new, 1), "w.yaml")
    assert err.value.field == field and err.value.expected == expected
