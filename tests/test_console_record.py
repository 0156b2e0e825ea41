"""The console keeps its run's MCAP: 409 until the run ends, then what `rex run --mcap` writes."""

from __future__ import annotations

import io
import json

import pytest

from rex_bt.console.app import TOKEN_HEADER, ConsoleRun
from rex_bt.run.runner import run_scenario
from rex_bt.viz.mcap_read import RECORD_TOPIC
from tests.safety_fixtures import paper
from tests.test_console_security import request


def test_the_mcap_download_waits_for_the_end_of_the_run() -> None:
    """/download/mcap with the token while the run goes on: 409 naming when it is ready."""
    run = ConsoleRun(paper(), speed=1e-3)
    run.start(0)
    try:
        status, body, _ = request(run, "GET", "/download/mcap", {TOKEN_HEADER: run.token})
    finally:
        run.stop()
    assert status == 409 and "ended" in json.loads(body)["error"]


def test_a_finished_runs_mcap_holds_its_log() -> None:
    """After the run: an MCAP whose /rex/record lines are the console's log download."""
    reader = pytest.importorskip("mcap.reader", reason="pip install mcap")
    run = ConsoleRun(paper())
    run.result = run_scenario(run.scenario, listeners=(run.record,))
    name, kind, body = run.download("mcap")
    assert name.endswith(".mcap") and kind == "application/octet-stream"
    lines = [m.data.decode() for _, _, m in
             reader.make_reader(io.BytesIO(body)).iter_messages(topics=[RECORD_TOPIC])]
    log = run.download("log")[2].decode().splitlines()
    assert [json.loads(x) for x in lines] == [json.loads(x) for x in log]
    assert json.loads(lines[-1])["type"] == "result"
    assert run.download("mcap")[2] == body  # finished once, the same bytes after
