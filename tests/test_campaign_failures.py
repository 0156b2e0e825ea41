"""A world that cannot load becomes a failed row, and the rest of the campaign completes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from rex_bt.campaign.store import read_jsonl
from rex_bt.world.worldgen import generate_world_text

REPO = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_a_malformed_world_is_a_failed_row_and_the_others_finish(tmp_path: Path) -> None:
    """Of two good worlds and one malformed YAML, the bad one is an `error` row with its message."""
    worlds = tmp_path / "worlds"
    worlds.mkdir()
    for name, seed in (("a_good.yaml", 11), ("c_good.yaml", 14)):  # quick volume runs
        (worlds / name).write_text(generate_world_text(seed), encoding="utf-8")
    (worlds / "b_broken.yaml").write_text("site: {length_x: [unclosed\n", encoding="utf-8")
    out = tmp_path / "out"
    done = subprocess.run(
        [sys.executable, "-m", "rex_bt.cli", "campaign", "--worlds", str(worlds),
         "--strategies", "volume", "--workers", "2", "--out", str(out)],
        capture_output=True, text=True, timeout=300,
    )
    assert done.returncode == 1, done.stderr  # 1: the campaign finished, some runs failed
    assert "3 runs (3 now, 0 resumed, 1 failed)" in done.stdout
    rows = {r["world"]: r for r in read_jsonl(out / "runs.jsonl")}
    assert sorted(rows) == ["a_good.yaml", "b_broken.yaml", "c_good.yaml"]
    broken = rows["b_broken.yaml"]
    assert broken["outcome"] == "error"
    assert broken["error"].startswith("WorldFileError: ")
    assert "b_broken.yaml" in broken["error"]
    assert broken["clips"] is None
    for name in ("a_good.yaml", "c_good.yaml"):
        assert rows[name]["outcome"] != "error"
        assert rows[name]["error"] is None
    assert "| error | 1 |" in (out / "summary.md").read_text(encoding="utf-8")
    for png in ("distributions.png", "excavated_vs_depth.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_reusing_a_folder_without_resume_is_one_sentence_and_exit_2(tmp_path: Path) -> None:
    """A second campaign into a folder that has rows stops with one line on stderr, status 2."""
    (tmp_path / "runs.jsonl").write_text('{"world": "a.yaml"}\n', encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "rex_bt.cli", "campaign", "--worlds", str(REPO / "worlds"),
         "--out", str(tmp_path)], capture_output=True, text=True, timeout=60,
    )
    assert done.returncode == 2
    assert done.stderr == (f"rex: {tmp_path}: already holds a campaign; add --resume or use "
                           "a new --out\n")
