"""A campaign row carries its world's ground, obstructions and seed, and what was struck."""

from __future__ import annotations

import json
from pathlib import Path

from rex_bt.campaign.execute import ROW_FIELDS, run_task
from rex_bt.campaign.plan import Task, world_seed_of
from rex_bt.campaign.run import CampaignConfig, _manifest
from rex_bt.campaign.store import check_manifest
from rex_bt.world.worldgen import generate_world_text

WORLDS = Path(__file__).resolve().parents[1] / "worlds"


def test_a_random_worlds_row_names_its_seed_ground_and_obstructions() -> None:
    """World seed 7 with 3 obstructions on a realistic ground: the row says 7, realistic, 3."""
    text = generate_world_text(7, obstructions=3, ground="realistic")
    row = run_task(Task("/x/world_00007.yaml", "volume", "paper1985", None, 0, text))
    assert row["error"] is None, row["error"]
    assert (row["world_seed"], row["ground"], row["obstructions"], row["seed"]) == (
        7, "realistic", 3, 0)
    assert set(row) == set(ROW_FIELDS)


def test_a_strike_row_names_the_object_struck() -> None:
    """The shipped strike world's row: outcome struck, struck_object the true tie bar, no seed."""
    path = WORLDS / "strike_unseen_bar.yaml"
    row = run_task(Task(str(path), "volume", "paper1985", None, 0, path.read_text()))
    assert (row["outcome"], row["struck_object"], row["world_seed"]) == (
        "struck", "tie_bar", None)
    assert row["ground"] in ("ideal", "realistic") and row["obstructions"] >= 1


def test_world_seed_is_read_only_from_the_generators_first_line() -> None:
    """`# Random world, seed 12: ...` gives 12; any other first line gives none."""
    assert world_seed_of(generate_world_text(12)) == 12
    assert world_seed_of("name: x\n# Random world, seed 3: late") is None
    assert world_seed_of(None) is None


def test_campaign_json_lists_the_rulebooks(tmp_path: Path) -> None:
    """The manifest names every rulebook the rows use, the default paper1985 too."""
    rules = tmp_path / "mine.yaml"
    rules.write_text((WORLDS.parent / "rex_bt" / "knowledge" / "improved.yaml").read_text())
    default = _manifest(CampaignConfig(out=tmp_path, random=1))
    assert [b["name"] for b in default["rulebooks"]] == ["paper1985"]
    books = _manifest(CampaignConfig(out=tmp_path, random=1, rules=("keyhole", str(rules))))
    assert [(b["name"], b["file"]) for b in books["rulebooks"]] == [
        ("keyhole", None), ("mine", str(rules.resolve()))]
    assert len(books["rulebooks"][1]["sha256"]) == 64


def test_a_campaign_from_before_the_rulebooks_key_still_resumes(tmp_path: Path) -> None:
    """An OUT whose campaign.json has no `rulebooks` resumes with the same arguments."""
    manifest = _manifest(CampaignConfig(out=tmp_path, random=1))
    old = {k: v for k, v in manifest.items() if k != "rulebooks"}
    (tmp_path / "campaign.json").write_text(json.dumps(old))
    check_manifest(tmp_path, manifest, resume=True)  # no "started with other arguments"
