"""A campaign's plots as PNG (matplotlib, Agg): distributions per strategy, excavated vs depth."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rex_bt.campaign.calibration import Calibration, calibrate
from rex_bt.campaign.execute import ERROR_OUTCOME, Row
from rex_bt.run.config import STRATEGY_NAMES

DISTRIBUTIONS = (
    ("excavated_pct", "excavated [%]"),
    ("primary_pct", "primary [%]"),
    ("sim_time_s", "simulated time [s]"),
    ("clips", "clips"),
    ("passed", "passed"),
)
LOG_SCALE = frozenset({"clips", "passed"})
MARKERS = {"element": ("o", 70), "sequence": ("s", 32), "volume": ("D", 10)}
COLOURS = {"element": "tab:red", "sequence": "tab:orange", "volume": "tab:blue"}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _groups(rows: list[Row]) -> list[tuple[str, str]]:
    """(strategy, rulebook) pairs in a stable order: the paper's strategies first."""
    order = {s: i for i, s in enumerate(STRATEGY_NAMES)}
    pairs = {(r["strategy"], r["rulebook"]) for r in rows}
    return sorted(pairs, key=lambda p: (order.get(p[0], len(order)), p[0], p[1]))


def _label(pair: tuple[str, str], rulebooks: int) -> str:
    return pair[0] if rulebooks == 1 else f"{pair[0]}\n{pair[1]}"


def plot_distributions(rows: list[Row], path: Path) -> Path | None:
    """Box-plot excavated %, primary %, sim time, clips and passed per strategy (and rulebook)."""
    done = [r for r in rows if r["outcome"] != ERROR_OUTCOME]
    if not done:
        return None
    plt = _pyplot()
    groups = _groups(done)
    n_books = len({p[1] for p in groups})
    fig, axes = plt.subplots(1, len(DISTRIBUTIONS), figsize=(3.2 * len(DISTRIBUTIONS), 4.2))
    for ax, (name, title) in zip(axes, DISTRIBUTIONS, strict=True):
        data = [[float(r[name]) for r in done if (r["strategy"], r["rulebook"]) == g
                 and r.get(name) is not None] for g in groups]
        boxes = ax.boxplot(data, patch_artist=True, widths=0.6,
                           medianprops={"color": "black"})
        if name in LOG_SCALE and all(v > 0 for d in data for v in d):
            ax.set_yscale("log")  # element and volume control differ by orders of magnitude
        ax.set_xticks(range(1, len(groups) + 1), [_label(g, n_books) for g in groups])
        for patch, group in zip(boxes["boxes"], groups, strict=True):
            patch.set_facecolor(COLOURS.get(group[0], "tab:gray"))
            patch.set_alpha(0.6)
        ax.set_title(title)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(f"{len(done)} finished runs, by strategy")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_excavated_vs_depth(rows: list[Row], path: Path) -> Path | None:
    """Scatter excavated % against the target's depth, coloured by strategy; a panel per rulebook.

    Nested hollow markers keep coincident points of the three strategies visible (the excavated
    result should not depend on the strategy).
    """
    done = [r for r in rows if r["outcome"] != ERROR_OUTCOME
            and r.get("target_depth_m") is not None and r.get("excavated_pct") is not None]
    if not done:
        return None
    plt = _pyplot()
    groups = _groups(done)
    books = sorted({p[1] for p in groups})
    fig, axes = plt.subplots(1, len(books), figsize=(7 * len(books), 5), squeeze=False)
    for ax, book in zip(axes[0], books, strict=True):
        for strategy in [g[0] for g in groups if g[1] == book]:
            pts = [r for r in done if r["strategy"] == strategy and r["rulebook"] == book]
            marker, size = MARKERS.get(strategy, ("o", 20))
            colour = COLOURS.get(strategy, "tab:gray")
            ax.scatter([r["target_depth_m"] for r in pts], [r["excavated_pct"] for r in pts],
                       s=size, marker=marker, facecolors="none", edgecolors=colour,
                       linewidths=1.2, label=f"{strategy} ({len(pts)})")
        ax.set_xlabel("target depth (top face below surface) [m]")
        ax.set_ylabel("excavated [%]")
        ax.set_title(f"Excavated share of the site against target depth ({book})")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_reliability(rows: list[Row], path: Path) -> Path | None:
    """The strike risk's reliability: measured against predicted, by decile, per group."""
    done = [r for r in rows if r["outcome"] != ERROR_OUTCOME]
    cals: list[tuple[tuple[str, str], Calibration]] = []
    for group in _groups(done):
        cal = calibrate([r for r in done if (r["strategy"], r["rulebook"]) == group])
        if cal is not None:
            cals.append((group, cal))
    if not cals:
        return None
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.2, 5.0))
    top = max(1.0, *(max(d.predicted_pct, d.measured_pct) for _, c in cals for d in c.deciles))
    ax.plot([0, top], [0, top], color="gray", lw=1, ls="--", label="perfect calibration")
    for (strategy, rulebook), cal in cals:
        ax.plot([d.predicted_pct for d in cal.deciles], [d.measured_pct for d in cal.deciles],
                marker="o", label=f"{strategy} / {rulebook}: {cal.measured} struck, "
                f"{cal.predicted:.1f} predicted [{cal.lo}, {cal.hi}]")
    ax.set_xlabel("predicted chance of a strike, decile mean [%]")
    ax.set_ylabel("runs that struck [%]")
    ax.set_title("Strike risk: reliability by decile")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def write_plots(rows: list[Row], out_dir: Path) -> list[Path]:
    """Write the figures into `out_dir`; return the paths written (none without finished runs)."""
    written = [plot_distributions(rows, out_dir / "distributions.png"),
               plot_excavated_vs_depth(rows, out_dir / "excavated_vs_depth.png"),
               plot_reliability(rows, out_dir / "reliability.png")]
    return [p for p in written if p is not None]
