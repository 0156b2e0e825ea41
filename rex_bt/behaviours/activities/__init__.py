"""One object per working activity (scan, primary, secondary); the leaves look them up here."""

from __future__ import annotations

from typing import Final

from rex_bt.behaviours.activities.base import Activity, element_for, element_of
from rex_bt.behaviours.activities.scan import Scan
from rex_bt.behaviours.activities.work import Primary, Secondary
from rex_bt.vocabulary import ActivityName

ACTIVITIES: Final[dict[ActivityName, Activity]] = {
    "scan": Scan(), "primary": Primary(), "secondary": Secondary()}

__all__ = ["ACTIVITIES", "Activity", "element_for", "element_of"]
