"""The README serves a user: two set-up commands in a venv, every statistic defined, no history.

CI runs the second command, and every link the README makes resolves.
"""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

from test_report import paper_result

from rex_bt.report import format_stats

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
MAX_WORDS = 2500


def _section(title: str) -> str:
    """The README's text under `## title`, up to the next `## `."""
    return README.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]


def setup_commands() -> list[str]:
    """The command lines (not comments) of the set-up section's shell block."""
    block = _section("Set up").split("```sh\n", 1)[1].split("```", 1)[0]
    return [line for line in block.splitlines() if line.strip() and not line.startswith("#")]


def test_two_setup_commands_each_in_a_venv() -> None:
    """Exactly two set-up commands, each making a venv; the first runs the paper's example."""
    first, second = setup_commands()  # exactly two
    assert all(c.startswith("python3 -m venv .venv && .venv/bin/python -m pip install ")
               for c in (first, second))
    assert first.endswith(".venv/bin/rex run") and second.endswith(".venv/bin/python -m pytest")


def test_ci_runs_the_readmes_test_command() -> None:
    """.ci/run holds command 2 verbatim, as a line of its own."""
    assert setup_commands()[1] in (ROOT / ".ci" / "run").read_text().splitlines()


def test_every_statistic_of_the_listing_is_defined_with_a_unit() -> None:
    """Each label `rex run` prints under statistics is a row of the README's table, unit given."""
    result = replace(paper_result(), stats=replace(
        paper_result().stats, floor_pct=10.6, time_floor_s=508.0, halt_overhead_s=21.0))
    labels = [line[2:].split("  ")[0] for line in format_stats(result).splitlines()[1:]
              if line.startswith("  ")]
    rows = {r.split("|")[1].strip(): r.split("|")[3].strip()
            for r in _section("The statistics").splitlines() if r.startswith("| ")}
    assert [label for label in labels if not rows.get(label)] == []


def test_no_development_history_and_short() -> None:
    """No issue numbers, sessions or commit hashes; about 2,500 words at most."""
    assert not re.search(r"\bissue \d+|\bsession \d+|\bcommit [0-9a-f]{7}", README, re.I)
    assert len(README.split()) <= MAX_WORDS


def test_every_relative_link_resolves() -> None:
    """Each `(docs/...)` link names a file that exists, and each `#anchor` a heading in it."""
    for target in re.findall(r"\]\(((?!https?:)[^)]+)\)", README):
        path, _, anchor = target.partition("#")
        file = ROOT / path
        assert file.is_file(), target
        if anchor:
            headings = {re.sub(r"[^a-z0-9 -]", "", h.lower()).replace(" ", "-")
                        for h in re.findall(r"^#+ (.+)$", file.read_text(), re.M)}
            assert anchor in headings, target
