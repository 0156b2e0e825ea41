"""The console refuses foreign Hosts, foreign Origins, requests without its token, large bodies."""

from __future__ import annotations

import contextlib
import http.client
import json
import socket
from collections.abc import Iterator

import pytest

from rex_bt.console.app import API_BODY_MAX_BYTES, HOST, TOKEN_HEADER, ConsoleRun, GuardedHandler
from tests.safety_fixtures import paper


@pytest.fixture(scope="module")
def console() -> Iterator[ConsoleRun]:
    """A console on a free port whose run crawls (it must not finish under the test)."""
    run = ConsoleRun(paper(), speed=1e-3)
    run.start(0)
    try:
        yield run
    finally:
        run.stop()


def request(run: ConsoleRun, method: str, path: str, headers: dict[str, str] | None = None
            ) -> tuple[int, str, dict[str, str]]:
    """One request to the console; its status, body and headers."""
    conn = http.client.HTTPConnection(HOST, run.port, timeout=10)
    try:
        conn.request(method, path, body=b"" if method == "POST" else None,
                     headers={"Host": f"{HOST}:{run.port}", **(headers or {})})
        resp = conn.getresponse()
        return resp.status, resp.read().decode(), dict(resp.getheaders())
    finally:
        conn.close()


@pytest.mark.parametrize("path", ["/", "/api/state"])
@pytest.mark.parametrize("host", ["evil.com", "evil.com:{port}", "127.0.0.1.evil.com:{port}",
                                  "127.0.0.1:1"])
def test_a_foreign_host_is_refused_on_every_route(console: ConsoleRun, path: str,
                                                  host: str) -> None:
    """DNS rebinding: a Host other than 127.0.0.1:PORT or localhost:PORT gets 403."""
    status, _, _ = request(console, "GET", path, {"Host": host.format(port=console.port)})
    assert status == 403


@pytest.mark.parametrize("host", ["127.0.0.1:{port}", "localhost:{port}", "[::1]:{port}"])
def test_the_own_host_may_read_the_state(console: ConsoleRun, host: str) -> None:
    """GET /api/state from this machine's browser, with the token, answers 200 with the JSON."""
    status, body, _ = request(console, "GET", "/api/state",
                              {"Host": host.format(port=console.port),
                               TOKEN_HEADER: console.token})
    assert status == 200 and "status" in json.loads(body)


@pytest.mark.parametrize("path", ["/", "/api/state", "/download/log", "/download/recording",
                                  "/download/mcap"])
def test_a_read_without_the_token_is_refused(console: ConsoleRun, path: str) -> None:
    """Reads need the token too (as Jupyter's): none or a wrong one gets 403 and no run data."""
    for headers in ({}, {TOKEN_HEADER: "wrong"}, {"Cookie": f"{console.cookie_name}=wrong"},
                    {"Cookie": f"rex_token_1={console.token}"}):
        status, body, _ = request(console, "GET", path, headers)
        assert status == 403, (path, headers)
        assert "token" in json.loads(body)["error"] and '"steps"' not in body


@pytest.mark.parametrize("how", ["header", "query", "cookie"])
def test_a_read_with_the_token_answers(console: ConsoleRun, how: str) -> None:
    """The token in the header, in ?token= or in the page's cookie: the state and log answer."""
    carry = {"header": ("", {TOKEN_HEADER: console.token}),
             "query": (f"?token={console.token}", {}),
             "cookie": ("", {"Cookie": f"{console.cookie_name}={console.token}"})}
    query, headers = carry[how]
    status, body, _ = request(console, "GET", "/api/state" + query, headers)
    assert status == 200 and "status" in json.loads(body)
    status, body, _ = request(console, "GET", "/download/log" + query, headers)
    assert status == 200 and json.loads(body.splitlines()[0])["type"] == "header"


def test_the_cookie_does_not_authorise_a_state_change(console: ConsoleRun) -> None:
    """A POST carrying the token only in the cookie is refused: writes need the header or query."""
    status, _, _ = request(console, "POST", "/api/stop",
                           {"Cookie": f"{console.cookie_name}={console.token}"})
    assert status == 403 and not console.operator.stop_requested


@pytest.mark.parametrize("path", ["/api/stop", "/api/resume"])
def test_a_state_change_without_the_token_is_refused(console: ConsoleRun, path: str) -> None:
    """No token, a wrong token, or the right token from a foreign Origin: 403, nothing happens."""
    own = f"http://{HOST}:{console.port}"
    for headers in ({}, {"Origin": own}, {TOKEN_HEADER: "wrong", "Origin": own},
                    {TOKEN_HEADER: console.token, "Origin": "http://evil.com"},
                    {TOKEN_HEADER: console.token, "Origin": "null"},
                    {TOKEN_HEADER: console.token, "Host": "evil.com"}):
        status, _, _ = request(console, "POST", path, headers)
        assert status == 403, headers
        assert not console.operator.stop_requested


def test_the_right_token_stops_and_resumes(console: ConsoleRun) -> None:
    """The token from the launch URL, same Origin (or none): Stop and Resume answer 200."""
    own = f"http://{HOST}:{console.port}"
    status, _, _ = request(console, "POST", "/api/stop", {TOKEN_HEADER: console.token,
                                                          "Origin": own})
    assert status == 200 and console.operator.stop_requested
    status, _, _ = request(console, "POST", f"/api/resume?token={console.token}")
    assert status == 200 and not console.operator.stop_requested


def test_the_launch_url_carries_a_fresh_token_and_sets_a_strict_cookie(
        console: ConsoleRun) -> None:
    """`url` has ?token=; loading it sets a SameSite=Strict cookie for this port; tokens differ."""
    assert console.url == f"http://{HOST}:{console.port}/?token={console.token}"
    assert len(console.token) >= 32 and ConsoleRun(paper()).token != console.token
    status, _, headers = request(console, "GET", f"/?token={console.token}")
    cookie = headers.get("Set-Cookie", "")
    assert status == 200 and f"rex_token_{console.port}={console.token}" in cookie
    assert "SameSite=Strict" in cookie
    status, _, plain = request(console, "GET", "/")
    assert status == 403 and "Set-Cookie" not in plain, "no token, no page and no cookie"
    status, _, again = request(console, "GET", "/", {"Cookie": cookie.split(";")[0]})
    assert status == 200 and "Set-Cookie" not in again, "a reload with the cookie gets the page"


def test_every_route_inherits_the_checks(console: ConsoleRun) -> None:
    """Each handler of the app is a GuardedHandler (routes added later are checked too)."""
    rules = console.app().default_router.rules[0].target.rules
    assert rules and all(issubclass(rule.target, GuardedHandler) for rule in rules)


def raw_request(run: ConsoleRun, head: str, body: bytes = b"", timeout_s: float = 5.0) -> bytes:
    """Send `head` (and `body`) on a raw socket; the first bytes of the answer (b"" on timeout)."""
    with socket.create_connection((HOST, run.port), timeout=timeout_s) as sock:
        sock.sendall(head.encode() + b"\r\n\r\n" + body)
        try:
            return sock.recv(4096)
        except TimeoutError:
            return b""


@pytest.mark.parametrize("path", ["/api/stop", "/api/state", "/api/speed?x=1"])
def test_a_request_without_the_token_is_refused_before_its_body(console: ConsoleRun,
                                                                 path: str) -> None:
    """Headers announcing 95 MB, no token, no body sent: 403 at once (the body is never read)."""
    head = (f"POST {path} HTTP/1.1\r\nHost: {HOST}:{console.port}\r\n"
            f"Content-Length: {95 * 2**20}")
    answer = raw_request(console, head)
    assert answer.startswith(b"HTTP/1.1 403"), answer[:80]
    assert not console.operator.stop_requested


def test_a_large_body_with_the_token_is_refused_before_it_is_read(console: ConsoleRun) -> None:
    """With the token, a body over API_BODY_MAX_BYTES gets 413 on its headers; a small one: 200."""
    base = f"POST /api/speed?x=0.001 HTTP/1.1\r\nHost: {HOST}:{console.port}\r\n" \
           f"{TOKEN_HEADER}: {console.token}\r\n"
    answer = raw_request(console, base + f"Content-Length: {API_BODY_MAX_BYTES + 1}")
    assert answer.startswith(b"HTTP/1.1 413"), answer[:80]
    assert b"at most" in answer
    answer = raw_request(console, base + "Content-Length: 10", b"0123456789")
    assert answer.startswith(b"HTTP/1.1 200"), answer[:80]


def test_a_chunked_body_is_capped(console: ConsoleRun) -> None:
    """A chunked body (no Content-Length) with the token is cut off past the cap: 400, closed."""
    head = (f"POST /api/speed?x=0.001 HTTP/1.1\r\nHost: {HOST}:{console.port}\r\n"
            f"{TOKEN_HEADER}: {console.token}\r\nTransfer-Encoding: chunked")
    chunk = b"%x\r\n%s\r\n" % (API_BODY_MAX_BYTES, b"x" * API_BODY_MAX_BYTES)
    with socket.create_connection((HOST, console.port), timeout=5) as sock:
        sock.sendall(head.encode() + b"\r\n\r\n")
        with contextlib.suppress(OSError):  # the server closes the connection past the cap
            for _ in range(64):
                sock.sendall(chunk)
        answer = b""
        with contextlib.suppress(OSError):
            while chunk_in := sock.recv(4096):
                answer += chunk_in
    assert answer.startswith(b"HTTP/1.1 400") and b"HTTP/1.1 200" not in answer, answer[:80]
