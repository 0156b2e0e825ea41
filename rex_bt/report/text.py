"""Small text conversions shared by the listing and the tables."""

from __future__ import annotations

import math

from rex_bt.world.units import IN_M


def format_duration(seconds: float) -> str:
    """Format simulated time as h:mm:ss, rounded to the second."""
    if not math.isfinite(seconds):
        return "n/a"
    total = round(max(seconds, 0.0))
    hours, rest = divmod(total, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}"


def format_length(meters: float | None) -> str:
    """Format a length in inches with meters beside it, `6.0 in (0.152 m)`; n/a if unknown."""
    if meters is None or not math.isfinite(meters):
        return "n/a"
    return f"{meters / IN_M:.1f} in ({meters:.3f} m)"


def format_pct(value: float) -> str:
    """Format a percentage with one decimal, n/a when not finite."""
    return f"{value:.1f} %" if math.isfinite(value) else "n/a"
