"""Imported by the campaign's forkserver before it forks workers: what every run imports.

Workers forked from a server that holds these modules start without importing them, so a
campaign pays that import once instead of once per worker. Dask workers can take it too
(`dask worker --preload rex_bt.campaign.preload ADDRESS`), so a first task does not import.
"""

from __future__ import annotations

import rex_bt.knowledge.rulebook
import rex_bt.run.config
import rex_bt.run.runner
import rex_bt.world.scenario  # noqa: F401
