"""The paper's Figure 3-1: the three control strategies side by side, and the paper's claims."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any, NamedTuple

from rex_bt.record.results import RunResult
from rex_bt.report.text import format_duration

STRATEGY_ORDER = ("element", "sequence", "volume")
AGREEMENT_POINTS = 0.5  # excavated % and primary % must agree within this across strategies


class PaperRow(NamedTuple):
    """One row of the paper's Figure 3-1 (its example data run)."""

    clips: int
    passed: int
    extensions: int
    excavated_pct: float
    primary_pct: float


PAPER_FIGURE_3_1: dict[str, PaperRow] = {
    "element": PaperRow(535, 396, 3, 79, 72),
    "sequence": PaperRow(165, 156, 3, 79, 72),
    "volume": PaperRow(23, 21, 1, 79, 72),
}


class Claim(NamedTuple):
    """One of the paper's claims about Figure 3-1, checked on these runs."""

    text: str
    holds: bool
    detail: str


def _ordered(results: Sequence[RunResult]) -> list[RunResult]:
    rank = {name: i for i, name in enumerate(STRATEGY_ORDER)}
    return sorted(results, key=lambda r: rank.get(r.strategy, len(rank)))


def _decreasing(results: list[RunResult], field: str) -> Claim:
    values = [int(getattr(r.stats, field)) for r in results]
    names = " > ".join(r.strategy for r in results)
    holds = len(values) >= 2 and all(a > b for a, b in itertools.pairwise(values))
    return Claim(f"{field} strictly decrease {names}", holds,
                 " > ".join(str(v) for v in values))


def _agree(results: list[RunResult], field: str) -> Claim:
    values = [float(getattr(r.stats, field)) for r in results]
    spread = max(values) - min(values) if values else 0.0
    return Claim(f"{field} agree within {AGREEMENT_POINTS} points", spread <= AGREEMENT_POINTS,
                 f"spread {spread:.2f}: {', '.join(f'{v:.1f}' for v in values)}")


def check_claims(results: Sequence[RunResult]) -> list[Claim]:
    """Check the paper's claims: less work and talk as control moves to the tool, same dig."""
    ordered = _ordered(results)
    return [
        _decreasing(ordered, "clips"),
        _decreasing(ordered, "passed"),
        _agree(ordered, "excavated_pct"),
        _agree(ordered, "primary_pct"),
    ]


def _cell(ours: str, paper: float | None) -> str:
    return ours if paper is None else f"{ours} ({paper:g})"


def format_compare(results: Sequence[RunResult], *, paper_rows: bool = True) -> str:
    """Figure 3-1 for these runs, the paper's example run in parentheses, then the claims."""
    ordered = _ordered(results)
    header: tuple[str, ...] = (
        "strategy", "clips", "passed", "extensions", "excavated %", "primary %", "strikes",
        "exposed %", "sim time", "floor %", "tool floor %", "time floor", "outcome",
        "truly exposed", "risk %")
    shares = list(dict.fromkeys(label for r in ordered for label, _ in r.stats.tool_shares()))
    header += tuple(f"{label} %" for label in shares)  # a world with more than the paper's tools
    rows: list[tuple[str, ...]] = []
    for r in ordered:
        p = PAPER_FIGURE_3_1.get(r.strategy) if paper_rows else None
        s = r.stats
        rows.append((
            r.strategy,
            _cell(str(s.clips), p.clips if p else None),
            _cell(str(s.passed), p.passed if p else None),
            _cell(str(s.extensions), p.extensions if p else None),
            _cell(f"{s.excavated_pct:.1f}", p.excavated_pct if p else None),
            _cell(f"{s.primary_pct:.1f}", p.primary_pct if p else None),
            str(s.strikes),
            f"{s.target_exposed_pct:.1f}" if s.target_exposed_pct is not None else "unknown",
            format_duration(s.sim_time_s),
            f"{s.floor_pct:.1f}" if s.floor_pct is not None else "n/a",
            f"{s.tool_floor_pct:.1f}" if s.tool_floor_pct is not None else "n/a",
            format_duration(s.time_floor_s) if s.time_floor_s is not None else "n/a",
            r.outcome,
            "yes" if s.true_exposed else "no",
            f"{100.0 * s.predicted_strike_risk:.1f}",
            *(f"{dict(s.tool_shares()).get(label, 0.0):.1f}" for label in shares),
        ))
    widths = [max(len(row[i]) for row in (header, *rows)) for i in range(len(header))]

    def line(cells: tuple[str, ...]) -> str:
        first = f"{cells[0]:<{widths[0]}}"
        rest = [f"{c:>{w}}" for c, w in zip(cells[1:], widths[1:], strict=True)]
        return "  ".join([first, *rest]).rstrip()

    world = ordered[0].world if ordered else "?"
    title = f"Figure 3-1 on {world}"
    if paper_rows:
        title += " (in parentheses: the paper's example data run, Figure 3-1)"
    out = [title, "", line(header), *(line(row) for row in rows), ""]
    for claim in check_claims(ordered):
        out.append(f"claim: {claim.text}: {'yes' if claim.holds else 'NO'} ({claim.detail})")
    return "\n".join(out)


def compare_as_json(results: Sequence[RunResult]) -> dict[str, Any]:
    """Return the comparison as one JSON document: runs in strategy order, the claims."""
    ordered = _ordered(results)
    return {
        "runs": [r.as_json() for r in ordered],
        "claims": [{"claim": c.text, "holds": c.holds, "detail": c.detail}
                   for c in check_claims(ordered)],
        "paper_figure_3_1": {k: v._asdict() for k, v in PAPER_FIGURE_3_1.items()},
    }
