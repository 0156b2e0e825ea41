"""Random realistic worlds (issue 13): seeded, valid, and the ideal world's text unchanged."""

from __future__ import annotations

from rex_bt.world.scenario import load_scenario_text
from rex_bt.world.worldgen import generate_world_text


def test_a_realistic_world_is_the_ideal_one_plus_its_ground() -> None:
    """Realistic adds a ground, map offsets and maybe a phantom; every other line is the ideal's."""
    for seed in range(21, 31):
        ideal = generate_world_text(seed)
        real = generate_world_text(seed, ground="realistic")
        assert ideal == generate_world_text(seed, ground="ideal")
        assert real == generate_world_text(seed, ground="realistic")
        assert "ground:" not in ideal and "offset" not in ideal and "map_only" not in ideal
        kept = [line for line in real.split("\n") if not line.startswith(("ground:", "    map:"))]
        if "map_only" in real:  # the phantom record is the last block of lines
            kept = [*kept[: next(i for i, x in enumerate(kept) if x.startswith("map_only:"))], ""]
        assert kept == [line for line in ideal.split("\n") if not line.startswith("    map:")]
        world = load_scenario_text(real, f"seed {seed}")
        assert world.physics.sensing == "realistic"


def test_realistic_worlds_draw_wrong_maps_and_phantoms() -> None:
    """Over 40 worlds some maps are off beyond their claim and some records are phantoms."""
    worlds = [load_scenario_text(generate_world_text(s, ground="realistic")) for s in range(40)]
    off = [o for w in worlds for o in w.objects
           if o.preplanned and max(abs(d) for d in o.map_offset_m) > o.map_uncertainty_m]
    assert len(off) >= 10
    assert 4 <= sum(bool(w.map_only) for w in worlds) <= 24
