"""`rex report LOG`: the listing and the statistics of a logged run, rebuilt from the log alone."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from rex_bt.errors import RexError, printable

NAME = "report"


def register(subparsers: Any) -> None:
    """Add `rex report`, once (`run` registers it too, since the CLI's list may not name us)."""
    if NAME in subparsers.choices:
        return
    parser = subparsers.add_parser(NAME, help="print the listing and statistics of a run log",
                                   description=__doc__)
    parser.add_argument("log", metavar="LOG",
                        help="a log written by `rex run --log` (or an MCAP by `--mcap`)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print what the log says; 0 if the target was exposed, 1 otherwise."""
    from rex_bt.record.log import LogError
    from rex_bt.viz.mcap_read import read_run_log

    log = read_run_log(args.log)  # JSON lines or MCAP
    try:
        return _report(args, log)
    except (KeyError, TypeError, ValueError, AttributeError, OverflowError) as err:
        raise LogError(f"{args.log}: a malformed log ({type(err).__name__}: {err})") from None


def _report(args: argparse.Namespace, log: Any) -> int:
    from rex_bt.record.log import LogError
    from rex_bt.report import format_report, result_from_events, result_from_json, site_of_log

    shown = printable(str(args.log))  # the path as typed, its control characters escaped
    if log.result is not None:
        try:
            result = result_from_json(log.result)
        except RexError as err:
            raise LogError(f"{args.log}: the result line is malformed: {err}") from None
    else:
        result = result_from_events(log.events, log.header)
        print(f"rex: {shown} has no result line (the run did not finish); statistics "
              "rebuilt from its events: clips, clearance, exposure and disagreement unknown",
              file=sys.stderr)
    if log.truncated:
        print(f"rex: {shown}: an incomplete last line was ignored", file=sys.stderr)
    if log.skipped:
        print(f"rex: {shown}: skipped {log.skipped} malformed line"
              f"{'s' if log.skipped != 1 else ''}", file=sys.stderr)
    if log.skipped_events:
        print(f"rex: {shown}: skipped {log.skipped_events} event"
              f"{'s' if log.skipped_events != 1 else ''} that do not read as their kind",
              file=sys.stderr)
    if args.json:
        print(json.dumps(result.as_json(), indent=2, sort_keys=True))
    else:
        print(format_report(result, site_of_log(log)))
    return 0 if result.outcome == "exposed" else 1
