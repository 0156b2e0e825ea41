"""What the console keeps of its run for the end: the log, the recording and the MCAP.

A listener: it keeps every event (the log is written from them on request, in the `rex run
--log` format), feeds a `Recorder`, whose page is baked only when someone asks for it, and an
MCAP writer into memory (`rex run --mcap`'s file), finished when the run has ended.
"""

from __future__ import annotations

import io
import tempfile
import threading
from dataclasses import asdict
from pathlib import Path
from typing import Any

from rex_bt.record.events import Event
from rex_bt.record.log import LogWriter, make_header
from rex_bt.record.results import RunResult
from rex_bt.world.scenario_types import Scenario


class RunRecord:
    """Events and a recorder of one console run."""

    def __init__(self, scenario: Scenario, strategy: str = "volume",
                 rulebook: str = "paper1985", seed: int = 0) -> None:
        from rex_bt.viz.recorder import Recorder

        self.scenario = scenario
        self.events: list[Event] = []
        self.recorder = Recorder()
        self._header = make_header(str(scenario.source), strategy, rulebook, seed,
                                   site=asdict(scenario.site))
        self._lock = threading.Lock()
        self._html: bytes | None = None
        from rex_bt.viz.mcap_sink import McapSink

        self._mcap_file = io.BytesIO()
        self.mcap = McapSink(self._mcap_file, self._header)
        self._mcap: bytes | None = None

    def attach(self, **kwargs: Any) -> None:
        """Let the recorder and the MCAP draw the site before the run starts."""
        self.recorder.attach(**kwargs)
        self.mcap.attach(**kwargs)

    def __call__(self, event: Event) -> None:
        """Keep the event."""
        with self._lock:
            self.events.append(event)
            self.recorder(event)
            self.mcap(event)

    def finish(self, result: RunResult) -> str:
        """The outcome and statistics as the CLI prints them."""
        from rex_bt.report import format_outcome, format_stats

        return f"{format_outcome(result)}\n\n{format_stats(result, self.scenario.site)}"

    def log_bytes(self, result: RunResult | None = None) -> bytes:
        """The run so far as a JSON-lines log (`rex report` reads it)."""
        with self._lock, tempfile.TemporaryDirectory(prefix="rex-console-") as tmp:
            path = Path(tmp) / "run.jsonl"
            writer = LogWriter(path, self._header)
            for event in self.events:
                writer(event)
            writer.close(result)
            return path.read_bytes()

    def html_bytes(self, result: RunResult | None) -> bytes:
        """The run as one offline page, baked once the run has ended (LookupError before)."""
        if result is None:
            raise LookupError("the recording is ready when the run has ended")
        with self._lock:
            if self._html is None:
                self._html = self.recorder.html(result, self.scenario.site).encode("utf-8")
            return self._html

    def mcap_bytes(self, result: RunResult | None) -> bytes:
        """The run as MCAP, finished once the run has ended (LookupError before)."""
        if result is None:
            raise LookupError("the MCAP is ready when the run has ended")
        with self._lock:
            if self._mcap is None:
                self.mcap.close(result)
                self._mcap = self._mcap_file.getvalue()
            return self._mcap
