"""Tests of rex_bt.world.worldgen and `rex new-world`: random worlds valid, spaced, reproducible."""

from pathlib import Path

import pytest

from rex_bt.cli import main
from rex_bt.world.scenario import load_scenario, load_scenario_text
from rex_bt.world.units import IN_M
from rex_bt.world.worldgen import MIN_GAP_IN, WorldgenError, generate_world_text


@pytest.mark.parametrize("seed", range(50))
def test_fifty_seeds_load_with_spacing(seed: int) -> None:
    """Every seed gives a loadable world with one preplanned target and objects 8 in apart."""
    k = seed % 5
    s = load_scenario_text(generate_world_text(seed, obstructions=k), f"seed{seed}.yaml")
    assert len(s.objects) == k + 1
    assert s.target.preplanned and s.target.map_uncertainty_m > 0
    for i, a in enumerate(s.objects):
        for b in s.objects[:i]:
            assert not a.bounds.inflated(MIN_GAP_IN * IN_M - 1e-9).overlaps(b.bounds)


def test_same_seed_same_text() -> None:
    """Generation is deterministic in the seed and differs across seeds."""
    assert generate_world_text(7, 3) == generate_world_text(7, 3)
    assert generate_world_text(7, 3) != generate_world_text(8, 3)


def test_mix_of_preplanned_and_unmapped_obstructions() -> None:
    """Across seeds, obstructions are mapped and not, pipes and rocks, along x and y."""
    objs = [
        o
        for seed in range(30)
        for o in load_scenario_text(generate_world_text(seed, 3)).objects
        if o.role == "obstruction"
    ]
    assert {o.preplanned for o in objs} == {True, False}
    assert "rock" in {o.material for o in objs}
    assert {o.bounds.size[0] > o.bounds.size[1] for o in objs if o.material != "rock"} == {
        True,
        False,
    }


def test_custom_site_size() -> None:
    """The site size follows site_ft."""
    s = load_scenario_text(generate_world_text(1, 1, site_ft=(3.0, 4.0, 4.0)))
    assert (s.site.length_x_m, s.site.width_y_m, s.site.depth_m) == pytest.approx(
        (0.9144, 1.2192, 1.2192)
    )


def test_impossible_request_is_a_rex_error() -> None:
    """Asking for more obstructions than fit raises WorldgenError, not a crash."""
    with pytest.raises(WorldgenError, match="cannot fit 40 obstructions 8 in apart"):
        generate_world_text(1, 40)


def test_cli_writes_and_prints(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`rex new-world` prints YAML to stdout, or writes --out, and the file validates."""
    assert main(["new-world", "--seed", "5", "--obstructions", "3"]) == 0
    printed = capsys.readouterr().out
    assert printed == generate_world_text(5, 3)
    out = tmp_path / "w.yaml"
    assert main(["new-world", "--seed", "5", "--obstructions", "3", "--out", str(out)]) == 0
    assert out.read_text() == printed
    assert len(load_scenario(out).objects) == 4


def test_cli_impossible_request_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    """An impossible new-world request exits 2 with one error line."""
    assert main(["new-world", "--seed", "1", "--obstructions", "40"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("rex: cannot fit 40 obstructions")


def test_a_movable_truck_world_differs_only_by_its_truck_line() -> None:
    """`movable_truck` adds one `truck:` line (three regions off the site); the rest is the same."""
    fixed = generate_world_text(59)
    movable = generate_world_text(59, movable_truck=True)
    added = [line for line in movable.splitlines() if line not in fixed.splitlines()]
    assert len(added) == 1 and added[0].startswith("truck: {movable: true, move_time: 10 min")
    truck = load_scenario_text(movable, "m.yaml").truck
    assert truck.movable and len(truck.park_regions) == 3 and truck.move_time_s == 600.0
