"""What `rex run` prints while it runs, and how it prints the report at the end.

On a terminal, stdout gets the listing's head at once and each step as the supervisor decides
it; the end then adds only the outcome and the statistics, so the screen holds the same report.
Off a terminal (a pipe, a file, the golden tests), stdout is the whole report at the end, byte
for byte as before. A one-line live status (simulated clock, tick, activity) goes to stderr
when stderr is a terminal. `--quiet` keeps both off; `--json` keeps stdout the JSON alone.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from typing import TextIO

from rex_bt.record.events import Listener
from rex_bt.record.results import RunResult
from rex_bt.report import format_outcome, format_report, format_stats
from rex_bt.report.listing import listing_head
from rex_bt.report.live import LiveListing, StatusLine
from rex_bt.run.config import RunConfig
from rex_bt.world.scenario_types import Site


def rulebook_name(config: RunConfig) -> str:
    """The name the result will give the run's rulebook (loaded once here, as the run will)."""
    from rex_bt.knowledge.rulebook import Rulebook, load_rulebook

    rules = config.rules
    if isinstance(rules, Rulebook):
        return rules.name
    return load_rulebook(rules).name


@dataclass
class LiveOutput:
    """The listeners that print as the run goes, and the report's printing at its end."""

    out: TextIO
    listing: LiveListing | None = None
    status: StatusLine | None = None
    listeners: tuple[Listener, ...] = field(default=())

    def finish(self) -> None:
        """The run ended (or failed): end the streamed listing, wipe the status line."""
        if self.listing is not None:
            self.listing.finish()
        if self.status is not None:
            self.status.clear()

    def print_report(self, result: RunResult, site: Site | None) -> None:
        """Print the report: all of it, or what the streamed listing has not shown yet."""
        if self.listing is None:
            print(format_report(result, site), file=self.out)
        else:
            print("\n" + "\n\n".join([format_outcome(result), format_stats(result, site)]),
                  file=self.out)


def live_output(args: argparse.Namespace, shown: str, config: RunConfig) -> LiveOutput:
    """Decide, from the options and where stdout and stderr go, what prints during the run."""
    out, err = sys.stdout, sys.stderr
    if getattr(args, "quiet", False):
        return LiveOutput(out)
    status = StatusLine(err) if err.isatty() else None
    if args.json or not out.isatty():
        return LiveOutput(out, None, status, (status,) if status is not None else ())
    head = listing_head(shown, config.strategy, rulebook_name(config), config.seed)
    listing = LiveListing(out, head, status)
    return LiveOutput(out, listing, status, (listing,))
