"""The reproduction: the paper's example under `paper1985` is byte-identical to the kept record.

The records in `tests/golden/` were written by `rex run worlds/paper_example.yaml --strategy S`
(and `--json`) before the second wave; any change to them is a change to the reproduction and
must be deliberate (regenerate them and say why in the commit). Statistics added since then are
additive: each is declared below, is left out before the comparison, and may change nothing else.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
GOLDEN = Path(__file__).with_name("golden")

# Statistics the second wave added to every run: JSON keys under "stats" (or top level), and the
# labels of their listing lines. Nothing else may differ from the record.
ADDITIVE_JSON_KEYS: frozenset[str] = frozenset({
    "floor_pct", "time_floor_s",  # issue 12: the floor
    "strikes_undetected", "strikes_misplaced", "strikes_planner",  # issue 13: strikes by cause
    "exposure_evidence", "true_exposed",  # issue 28: what was seen and matched; the truth's verdict
    "predicted_strike_risk", "strike_risk",  # issue 29: the strike risk believed
    "benches", "tool_floor_pct",  # issue 24: benches for the arm; the tool-aware floor
})
ADDITIVE_LISTING_LABELS: tuple[str, ...] = ("floor ", "time floor ", "strikes by cause",
                                            "truly exposed", "evidence:", "strike risk",
                                            "tool floor")


def _rex(*argv: str) -> str:
    done = subprocess.run([sys.executable, "-m", "rex_bt.cli", *argv], capture_output=True,
                          text=True, cwd=REPO, check=False, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout


def _without_additive(doc: dict[str, object]) -> dict[str, object]:
    kept = {k: v for k, v in doc.items() if k not in ADDITIVE_JSON_KEYS}
    stats = kept.get("stats")
    if isinstance(stats, dict):
        kept["stats"] = {k: v for k, v in stats.items() if k not in ADDITIVE_JSON_KEYS}
    return kept


@pytest.mark.parametrize("strategy", ["element", "sequence", "volume"])
def test_paper_example_json_is_the_kept_record(strategy: str) -> None:
    """The JSON of each strategy's paper run, less declared additions, is the record's bytes."""
    got = _rex("run", "worlds/paper_example.yaml", "--strategy", strategy, "--json")
    record = (GOLDEN / f"paper1985_{strategy}.json").read_text()
    if got == record:
        return
    # Re-serialise in the record's own layout (it is what `--json` writes) to compare bytes.
    indent = 2 if record.startswith("{\n  ") else None
    trimmed = json.dumps(_without_additive(json.loads(got)), indent=indent, sort_keys=True)
    assert trimmed.strip() == record.strip()


@pytest.mark.parametrize("strategy", ["element", "sequence", "volume"])
def test_paper_example_listing_is_the_kept_record(strategy: str) -> None:
    """The listing and Figure 3-1 (past its header), less declared additions, are the record."""
    got = _rex("run", "worlds/paper_example.yaml", "--strategy", strategy).split("\n", 1)[1]
    kept = [line for line in got.split("\n")
            if not any(line.strip().startswith(label) for label in ADDITIVE_LISTING_LABELS)]
    assert "\n".join(kept) == (GOLDEN / f"paper1985_{strategy}.txt").read_text()
