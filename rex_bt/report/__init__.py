"""The run's report: the explanation listing, the statistics, Figure 3-1, and replay from a log.

Every function here is a pure function of `RunResult`s (or of a log), so the console, the viewer
and the `rex` command print the same text.
"""

from rex_bt.report.compare import (
    PAPER_FIGURE_3_1,
    Claim,
    PaperRow,
    check_claims,
    compare_as_json,
    format_compare,
)
from rex_bt.report.listing import (
    field_goal_line,
    format_listing,
    format_outcome,
    format_report,
    format_stats,
)
from rex_bt.report.replay import result_from_events, result_from_json, result_from_log, site_of_log
from rex_bt.report.text import format_duration, format_length

__all__ = [
    "PAPER_FIGURE_3_1",
    "Claim",
    "PaperRow",
    "check_claims",
    "compare_as_json",
    "field_goal_line",
    "format_compare",
    "format_duration",
    "format_length",
    "format_listing",
    "format_outcome",
    "format_report",
    "format_stats",
    "result_from_events",
    "result_from_json",
    "result_from_log",
    "site_of_log",
]
