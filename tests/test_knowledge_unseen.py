"""What the scans cannot promise: the slit, empty looks at map records, rescans from deeper."""

from __future__ import annotations

from pathlib import Path

from rex_bt.interface import Detection
from rex_bt.knowledge.site_frame import TargetFrame
from rex_bt.knowledge.unseen import (
    SLIT_RULE,
    LookRules,
    deeper_rescan,
    empty_looks,
    extend_crossings,
    slit_decision,
)
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_world
from rex_bt.world.geometry import Cuboid
from rex_bt.world.scenario import load_scenario
from rex_bt.world_model.model import WorldModel
from rex_bt.world_model.objects import Domain
from rex_bt.world_model.preplan import from_preplan

WORLDS = Path(__file__).resolve().parent.parent / "worlds"
FT, IN = 0.3048, 0.0254


def _phantom_model() -> WorldModel:
    """phantom_and_plastic's preplan with the target confirmed where the map draws it."""
    model = from_preplan(load_scenario(WORLDS / "phantom_and_plastic.yaml").spec)
    target = model.objects["gas_main"]
    model.integrate([Detection(target.bounds, 0.02, "radar", True, model.site)])
    assert model.target is not None
    return model


def _frame(model: WorldModel) -> TargetFrame:
    assert model.target is not None
    return TargetFrame.of(model.site, model.target.envelope, 6 * IN, 12 * IN)


def test_the_slit_runs_along_the_trench_middle_down_to_the_augers_floor() -> None:
    """One air-knife slit, the knife's width, centred on the target, floor to the given depth."""
    model = _phantom_model()
    frame = _frame(model)
    slit = slit_decision(model, frame, (0.0, 5 * FT), 4 * IN, -3 * FT)
    assert slit is not None and slit.activity == "secondary" and slit.rule == SLIT_RULE
    assert slit.domain is not None
    assert abs(slit.domain.size[1] - 4 * IN) < 1e-9 and slit.domain.size[0] == 5 * FT
    assert abs(slit.domain.center[1] - model.objects["gas_main"].bounds.center[1]) < 1e-9
    assert (slit.domain.lo[2], slit.domain.hi[2]) == (-3 * FT, 0.0)
    assert slit_decision(model, frame, (0.0, 5 * FT), 4 * IN, -0.01) is None  # too shallow


def test_a_line_the_slit_uncovers_runs_on_across_the_site() -> None:
    """An uncovered stub filling the slit's width is extended across; a stone in it is not."""
    model = _phantom_model()
    frame = _frame(model)
    slit = Cuboid((0.0, 2.8 * FT, -3 * FT), (5 * FT, 2.8 * FT + 4 * IN, 0.0))
    stub = Cuboid((2.4 * FT, slit.lo[1], -2.6 * FT), (2.6 * FT, slit.hi[1], -2.4 * FT))
    stone = Cuboid((1.0 * FT, slit.lo[1] + IN, -1.1 * FT), (1.1 * FT, slit.lo[1] + 2 * IN, -FT))
    model.integrate([Detection(stub, 0.01, "exposure"), Detection(stone, 0.01, "exposure")],
                    exposed=True)
    name = {o.bounds: n for n, o in model.objects.items()}
    assert extend_crossings(model, frame, slit) == [name[stub]]
    line = model.objects[name[stub]].bounds
    assert (line.lo[1], line.hi[1]) == (0.0, 5 * FT) and line.lo[0] == stub.lo[0]
    assert model.objects[name[stone]].bounds == stone


def test_a_record_not_seen_is_possible_until_two_looks_from_different_heights() -> None:
    """An empty look within range counts once per height; the second height clears the record."""
    model = _phantom_model()
    rules = LookRules(trusted_range_m=36 * IN, clear_after=2)
    looks: dict[str, tuple[float, ...]] = {}
    site = model.site
    first = empty_looks(model, site, 0.1, rules, looks)
    assert len(first) == 1 and "old_drain not seen" in first[0] and "possible" in first[0]
    assert empty_looks(model, site, 0.1, rules, looks) == []  # the same look again
    assert "old_drain" in model.objects
    far = LookRules(trusted_range_m=12 * IN, clear_after=2)  # too far above it to count
    assert empty_looks(model, site, -0.2, far, looks) == [] and looks["old_drain"] == (0.1,)
    cleared = empty_looks(model, site, -0.3, rules, looks)
    assert "believed absent" in cleared[0] and "old_drain" not in model.objects
    assert "gas_main" in model.objects  # the confirmed target is never counted


def test_a_deeper_floor_is_scanned_only_where_the_head_fits() -> None:
    """A trench floor a step below the last scan: a rescan if the head fits, else why not."""
    model = _phantom_model()
    site = model.site
    model.domains.append(Domain("top surface", "scan", site, "down", "completed", "scan"))
    narrow = Cuboid((0.0, 2.5 * FT, -2 * FT), (5 * FT, 3.75 * FT, 0.0))
    model.domains.append(Domain("trench layer 1 / 1", "primary", narrow, "down", "completed",
                                "keyhole::trench_layer"))
    assert deeper_rescan(model, (0.6, 0.6), 0.15, 3 * FT) == (None, "")  # not deep enough
    none, why = deeper_rescan(model, (0.6, 0.6), 0.15, FT)
    assert none is None and "does not fit the 15 in trench" in why
    rescan, why = deeper_rescan(model, (0.2, 0.2), 0.05, FT)
    assert rescan is not None and why == "" and rescan.domain is not None
    assert rescan.domain.hi[2] == -2 * FT and rescan.rule == "keyhole::rescan_deeper"


def test_the_issue_13_worlds_are_exposed_without_a_strike_under_keyhole() -> None:
    """The map 1 ft off claiming 3 in, and a phantom record with an unmapped plastic line."""
    for world in ("map_off_target.yaml", "phantom_and_plastic.yaml"):
        result = run_world(WORLDS / world, RunConfig(rules="keyhole"))
        assert result.outcome == "exposed" and result.stats.target_exposed_pct == 100.0, world
        assert result.stats.strikes == 0, world
    assert any(s.rule == SLIT_RULE for s in result.steps)


def test_a_phantom_record_is_cleared_after_two_empty_looks_on_some_seed() -> None:
    """Over seeds 0-9 the phantom old_drain is at least once believed absent after empty looks.

    Whether the scans look twice at its place depends on the sensors' luck (since the draws
    are keyed by the world too, session 6); the clearing itself is the rule under test.
    """
    cleared = 0
    for seed in range(10):
        result = run_world(WORLDS / "phantom_and_plastic.yaml", RunConfig(rules="keyhole",
                                                                          seed=seed))
        assert result.stats.strikes == 0 and result.stats.target_exposed_pct >= 95.0, seed
        cleared += any("map and scan disagree: old_drain not seen" in s.reason
                       for s in result.steps)
    assert cleared >= 1
