"""The live session's server dies with the command (SIGTERM too) and answers only local Hosts."""

from __future__ import annotations

import http.client
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from urllib.parse import urlsplit

import pytest

from rex_bt.viz.live import check_server, start_local_server

SCRIPT = """
import argparse, time
from rex_bt.commands.viz_options import add_viz_arguments, viz_session
p = argparse.ArgumentParser(); add_viz_arguments(p)
with viz_session(p.parse_args(["--viz"])) as listeners:
    time.sleep(60)
"""


def _servers_of(parent: int) -> list[str]:
    done = subprocess.run(["pgrep", "-f", "rex_bt.viz.meshcat_server"], capture_output=True,
                          text=True, check=False)
    out = []
    for pid in done.stdout.split():
        ppid = subprocess.run(["ps", "-o", "ppid=", "-p", pid], capture_output=True, text=True,
                              check=False).stdout.strip()
        if ppid == str(parent):
            out.append(pid)
    return out


def test_sigterm_stops_the_server() -> None:
    """SIGTERM to a `--viz` command leaves no meshcat server behind."""
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT], stderr=subprocess.PIPE, text=True)
    assert proc.stderr is not None
    deadline = time.monotonic() + 20
    line = ""
    while "rex: meshcat viewer at" not in line and time.monotonic() < deadline:
        line = proc.stderr.readline()
    assert "http://127.0.0.1:" in line, line
    servers = _servers_of(proc.pid)
    assert servers, "the session started no server"
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=15)
    time.sleep(0.3)
    alive = [pid for pid in servers if subprocess.run(
        ["kill", "-0", pid], capture_output=True, check=False).returncode == 0]
    assert not alive, f"meshcat servers {alive} outlived SIGTERM"


@pytest.fixture(scope="module")
def meshcat_port() -> Iterator[int]:
    """The web port of our meshcat server, started on 127.0.0.1 here and killed after."""
    proc, zmq_url = start_local_server()
    try:
        port = urlsplit(check_server(zmq_url)).port
        assert port is not None
        yield port
    finally:
        proc.kill()
        proc.wait(timeout=10)


UPGRADE = {"Upgrade": "websocket", "Connection": "Upgrade", "Sec-WebSocket-Version": "13",
           "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ=="}


def _status(port: int, path: str, host: str, headers: dict[str, str] | None = None) -> int:
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    try:
        conn.request("GET", path, headers={"Host": host, **(headers or {})})
        return conn.getresponse().status
    finally:
        conn.close()


@pytest.mark.parametrize("host", ["evil.example:{port}", "evil.example",
                                  "127.0.0.1.evil.example:{port}", "127.0.0.1:1", "localhost"])
def test_meshcat_refuses_a_foreign_host(meshcat_port: int, host: str) -> None:
    """DNS rebinding: a foreign Host gets 403 on the viewer page and on the scene's websocket."""
    host = host.format(port=meshcat_port)
    assert _status(meshcat_port, "/static/", host) == 403
    assert _status(meshcat_port, "/", host, UPGRADE) == 403


@pytest.mark.parametrize("name", ["127.0.0.1", "localhost", "[::1]"])
def test_meshcat_serves_this_machine(meshcat_port: int, name: str) -> None:
    """127.0.0.1, localhost or [::1] with the server's port: the page (200), the websocket (101)."""
    host = f"{name}:{meshcat_port}"
    assert _status(meshcat_port, "/static/", host) == 200
    assert _status(meshcat_port, "/", host, UPGRADE) == 101
