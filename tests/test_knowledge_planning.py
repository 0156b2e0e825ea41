"""The paper1985 knowledge plans the paper's example as its section 3.3 lists it."""

from __future__ import annotations

from dataclasses import replace

from knowledge_fixtures import PAPER_STEPS, dry_run

from rex_bt.knowledge.rulebook import load_rulebook


def test_paper_example_follows_the_papers_steps_3_to_12() -> None:
    """With instant tools the knowledge chooses the paper's ten activities, then stops exposed."""
    steps, outcome, _, site = dry_run("paper_example.yaml")
    assert steps == PAPER_STEPS
    assert outcome == "exposed"
    metrics = site.metrics()
    assert metrics.strikes == 0
    assert metrics.target_exposed_pct == 100.0


def test_top_slice_threshold_is_one_line_of_data() -> None:
    """Raising rule 3's 18 in to 30 in skips the top slice (the obstruction is at 28 in)."""
    paper = load_rulebook()
    rules = replace(paper, top_slice=replace(paper.top_slice, min_depth_m=30 * 0.0254))
    steps, outcome, _, _ = dry_run("paper_example.yaml", rules)
    assert ("primary", "top slice") not in steps
    assert outcome == "exposed"


def test_too_deep_target_ends_not_found_after_the_fallback_sequence() -> None:
    """Scan, scan again, top slice, scan, then stop: the paper's rule 2."""
    steps, outcome, model, _ = dry_run("too_deep.yaml")
    assert [a for a, _ in steps] == ["scan", "scan", "primary", "scan"]
    assert steps[2] == ("primary", "top slice")
    assert outcome == "not_found"
    assert model.target is None


def test_the_obstruction_is_unknown_until_the_first_scan() -> None:
    """The world model starts from the map only: the unmapped water line is not in it."""
    from knowledge_fixtures import WORLDS

    from rex_bt.world.scenario import load_scenario
    from rex_bt.world_model.preplan import from_preplan

    model = from_preplan(load_scenario(WORLDS / "paper_example.yaml").spec)
    assert sorted(model.objects) == ["gas_main"]
    assert model.objects["gas_main"].status == "suspected"
    assert model.target is None


def test_every_shipped_world_ends_without_a_strike() -> None:
    """Each shipped world stops with a sensible outcome and no primary strike."""
    for world in ["rex_field.yaml", "target_along_y.yaml", "plastic_target.yaml",
                  "rock_over_target.yaml"]:
        _, outcome, _, site = dry_run(world)
        assert outcome in ("exposed", "unreachable"), world
        assert site.metrics().strikes == 0, world


def test_improved_rules_trench_where_the_1985_rules_give_up() -> None:
    """An obstruction over both corner bands: paper1985 stops unreachable, `improved` trenches."""
    import tempfile
    from pathlib import Path

    from rex_bt.world.worldgen import generate_world_text

    with tempfile.TemporaryDirectory() as tmp:
        world = Path(tmp) / "random_11.yaml"
        world.write_text(generate_world_text(11, obstructions=2))
        steps, outcome, _, _ = dry_run(str(world))
        assert outcome == "unreachable"
        assert not any(a == "primary" for a, _ in steps)
        steps, outcome, _, site = dry_run(str(world), load_rulebook("improved"))
        assert outcome == "exposed"
        assert ("secondary", "trench 1") in steps
        assert site.metrics().strikes == 0
