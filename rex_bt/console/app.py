"""The console's web app (tornado) and the run it drives in a background thread."""

from __future__ import annotations

import asyncio
import contextlib
import hmac
import json
import secrets
import threading
from typing import Any

import tornado.httpserver
import tornado.netutil
import tornado.web

from rex_bt.behaviours.context import RunContext
from rex_bt.console.pacing import Pacer, check_speed
from rex_bt.console.record import RunRecord
from rex_bt.console.state import ConsoleState
from rex_bt.knowledge.rulebook import SHIPPED
from rex_bt.record.events import Event, Listener
from rex_bt.record.results import RunResult
from rex_bt.run.config import RunConfig
from rex_bt.safety.operator import Operator
from rex_bt.viz.loopback import HOST, loopback_hosts
from rex_bt.world.scenario_types import Scenario

TOKEN_HEADER = "X-REX-Token"
API_BODY_MAX_BYTES = 4096  # no route takes a body (parameters are in the query): a small cap


@tornado.web.stream_request_body  # so prepare() runs on the headers, before any body is read
class GuardedHandler(tornado.web.RequestHandler):
    """Every console route: the request checks run before any body or handler method (403).

    DNS rebinding: a Host other than 127.0.0.1 / localhost / [::1] with our port is refused on
    every method. Reads and writes need the per-launch token, in the X-REX-Token header or
    ?token= (a read also takes the page's SameSite=Strict cookie, set only by loading the page
    with the token: a GET with neither is refused, issue 26; /favicon.ico alone needs none).
    CSRF: anything but GET/HEAD also needs a same-origin Origin (or none) and the token in the
    header or the query, which a foreign page can neither know nor send without a preflight we
    never grant. Bodies: with
    `stream_request_body` tornado calls prepare() before reading the body, so a refused request
    is answered without its body being read, and an accepted one may carry at most
    API_BODY_MAX_BYTES (413 above; the server caps every connection at that size too).
    Every JSON answer is strict (no NaN or Infinity): `write` is the one place it is encoded.
    """

    SAFE_METHODS = ("GET", "HEAD")

    def initialize(self, console: ConsoleRun) -> None:
        """Every route is handed the console it serves."""
        self.console = console

    def prepare(self) -> None:
        """Refuse foreign hosts, foreign origins, requests without the token, large bodies."""
        allowed = self.console.allowed_hosts()
        if self.request.host not in allowed:
            raise tornado.web.HTTPError(403, "foreign Host %s", self.request.host)
        safe = self.request.method in self.SAFE_METHODS
        origin = self.request.headers.get("Origin")
        if not safe and origin is not None and origin not in {f"http://{h}" for h in allowed}:
            raise tornado.web.HTTPError(403, "foreign Origin %s", origin)
        if not self.console.token_ok(self.given_token(cookie=safe)):
            raise tornado.web.HTTPError(403, "missing or wrong token: open the URL the console "
                                             "printed (with ?token=)")
        length = self.request.headers.get("Content-Length", "0")
        if not length.isdigit() or int(length) > API_BODY_MAX_BYTES:
            raise tornado.web.HTTPError(413, "the console takes bodies of at most %d bytes",
                                        API_BODY_MAX_BYTES)

    def given_token(self, *, cookie: bool) -> str:
        """The token the request carries: header, ?token=, or (when `cookie`) the page's cookie."""
        given = self.request.headers.get(TOKEN_HEADER) or self.get_query_argument("token", "")
        if not given and cookie:
            given = self.get_cookie(self.console.cookie_name, "")
        return given

    def data_received(self, chunk: bytes) -> None:
        """No route reads a body; the connection's cap bounds what arrives."""

    def check_xsrf_cookie(self) -> None:
        """The token check in `prepare` is ours (tornado's xsrf cookies are off)."""

    def write(self, chunk: str | bytes | dict[str, Any]) -> None:
        """Write `chunk`; a dict as strict JSON (ValueError on NaN or Infinity, never sent)."""
        if isinstance(chunk, dict):
            self.set_header("Content-Type", "application/json; charset=UTF-8")
            chunk = json.dumps(chunk, allow_nan=False).replace("</", "<\\/")
        super().write(chunk)

    def write_error(self, status_code: int, **kwargs: Any) -> None:
        """The refusal as JSON with its reason (the page shows it), never a traceback."""
        err = kwargs.get("exc_info", (None, None, None))[1]
        message = self._reason
        if isinstance(err, tornado.web.HTTPError) and err.log_message:
            message = err.log_message % err.args if err.args else err.log_message
        self.finish({"error": message})


class _Page(GuardedHandler):
    def get(self) -> None:
        from rex_bt.console.view import console_page

        if self.console.token_ok(self.get_query_argument("token", "")):
            # the page loaded with the token keeps it for reloads without it (this port only)
            self.set_cookie(self.console.cookie_name, self.console.token,
                            samesite="Strict", path="/")
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.write(console_page(self.console.viewer_url))


class _State(GuardedHandler):
    def get(self) -> None:
        pacer = self.console.pacer
        self.write({**self.console.state.snapshot(), "held": pacer.held,
                    "started": pacer.started, "speed": pacer.speed})


class _Stop(GuardedHandler):
    def post(self) -> None:
        self.console.state.pressed_stop()
        self.console.operator.stop()
        self.console.pacer.release()  # a held run must tick to halt
        self.console.pacer.wake()  # and a pacing one must not sleep out its pace first
        self.write({"ok": True})


class _Resume(GuardedHandler):
    def post(self) -> None:
        self.console.operator.resume()
        self.console.pacer.release()  # a resumed run runs (a Pause while halted is undone)
        self.write({"ok": True})


class _Pacing(_Page):
    """Start, Pause and Tick pace a run that can tick: refused (409) while it is halted."""

    def prepare(self) -> None:
        """The guards' checks, then: a halted run waits for Resume, not for the pacer."""
        super().prepare()
        if self.request.method == "POST" and self.console.state.snapshot()["status"] == "halted":
            raise tornado.web.HTTPError(409, "the run is halted: Resume or Restart it")


class _Start(_Pacing):
    def post(self) -> None:
        self.console.pacer.release()
        self.write({"ok": True})


class _Pause(_Pacing):
    def post(self) -> None:
        self.console.pacer.hold()
        self.write({"ok": True})


class _Tick(_Pacing):
    def post(self) -> None:
        self.console.pacer.single_tick()
        self.write({"ok": True})


# the page's icon (a yellow excavator bucket on a dark square), so /favicon.ico is no 404
FAVICON_SVG = ('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 16 16">'
               '<rect width="16" height="16" rx="3" fill="#333"/>'
               '<path d="M3 4h7l3 4-3 4H6z" fill="#f0b020"/></svg>')


class _Favicon(GuardedHandler):
    """The icon needs no token (it says nothing of the run); foreign hosts are still refused."""

    def prepare(self) -> None:
        """Only the Host check: a browser asks for the icon without the page's token."""
        if self.request.host not in self.console.allowed_hosts():
            raise tornado.web.HTTPError(403, "foreign Host %s", self.request.host)

    def get(self) -> None:
        self.set_header("Content-Type", "image/svg+xml")
        self.set_header("Cache-Control", "max-age=86400")
        self.write(FAVICON_SVG)


class _Speed(_Page):
    def post(self) -> None:
        try:
            self.console.pacer.set_speed(check_speed(self.get_query_argument("x")))
        except ValueError as err:
            raise tornado.web.HTTPError(400, "x: %s", err) from None
        self.write({"ok": True, "speed": self.console.pacer.speed})


class _View(_Page):
    """The 3-D view's camera preset (?camera=) and soil x-ray (?xray=0|1)."""

    def post(self) -> None:
        from rex_bt.viz.live_camera import PRESETS

        camera = self.get_query_argument("camera", None)
        xray = self.get_query_argument("xray", None)
        if camera is not None and camera not in PRESETS:
            raise tornado.web.HTTPError(400, "camera: one of %s", ", ".join(PRESETS))
        if xray not in (None, "0", "1"):
            raise tornado.web.HTTPError(400, "xray: 0 or 1")
        views = [v for v in self.console.listeners if callable(getattr(v, "view", None))]
        if not views:
            raise tornado.web.HTTPError(409, "this console has no 3-D view")
        for view in views:
            getattr(view, "view")(camera, None if xray is None else xray == "1")  # noqa: B009
        self.write({"ok": True})


class _Restart(_Page):
    def post(self) -> None:
        self.console.restart()
        self.write({"ok": True})


class _Download(_Page):
    def get(self, what: str = "log") -> None:
        try:
            name, kind, body = self.console.download(what)
        except LookupError as err:
            raise tornado.web.HTTPError(409, str(err)) from None
        self.set_header("Content-Type", kind)
        self.set_header("Content-Disposition", f'attachment; filename="{name}"')
        self.write(body)


class ConsoleRun:
    """One run ticking in a thread at `speed` times simulated time, and its web app."""

    def __init__(self, scenario: Scenario, *, viewer_url: str = "about:blank",
                 listeners: tuple[Listener, ...] = (), speed: float = 60.0,
                 config: RunConfig | None = None, paused: bool = False) -> None:
        self.scenario = scenario
        self.viewer_url = viewer_url
        self.speed = speed
        self.paused = paused  # launched held (`--paused`): a Restart starts held again
        self.pacer = Pacer(speed, held=paused)
        self.state = ConsoleState()
        self.operator = Operator()
        self.listeners = listeners
        for listener in listeners:  # the 3-D view glides the arm at the console's pace
            if hasattr(listener, "speed_of"):
                listener.speed_of = lambda: self.pacer.speed
        self.config = config or RunConfig()
        self.result: RunResult | None = None
        self.port = 0
        self.token = secrets.token_urlsafe(24)  # per launch, printed only in the console's URL
        self._threads: list[threading.Thread] = []
        self._loop: asyncio.AbstractEventLoop | None = None
        self._server: tornado.httpserver.HTTPServer | None = None
        self._closing = threading.Event()
        self.record = self._new_record()

    @property
    def url(self) -> str:
        """The page's address with the token, to print and to open (as Jupyter does)."""
        return f"http://{HOST}:{self.port}/?token={self.token}"

    @property
    def cookie_name(self) -> str:
        """The page's cookie holding the token (one per port: several consoles may run)."""
        return f"rex_token_{self.port}"

    def allowed_hosts(self) -> frozenset[str]:
        """The Host headers of requests from this machine's own browser."""
        return loopback_hosts(self.port)

    def token_ok(self, given: str) -> bool:
        """Compare in constant time."""
        return bool(given) and hmac.compare_digest(given.encode(), self.token.encode())

    def app(self) -> tornado.web.Application:
        """The routes: the page, its JSON, Stop and Resume."""
        args = {"console": self}
        return tornado.web.Application([
            (r"/", _Page, args), (r"/api/state", _State, args),
            (r"/api/stop", _Stop, args), (r"/api/resume", _Resume, args),
            (r"/api/start", _Start, args), (r"/api/pause", _Pause, args),
            (r"/api/tick", _Tick, args), (r"/api/speed", _Speed, args),
            (r"/api/restart", _Restart, args), (r"/api/view", _View, args),
            (r"/download/(log|recording|mcap)", _Download, args),
            (r"/favicon.ico", _Favicon, args),
        ])

    def _pace(self, ctx: RunContext) -> None:
        """After each tick, keep pace (and wait while the operator holds the run)."""
        self.state.ticked(ctx.bus.tick)
        self.pacer.after_tick(ctx.clock_s)
        self.state.tick_starts()

    def _run(self) -> None:
        from rex_bt.run.runner import run_scenario

        state, record = self.state, self.record
        try:
            result = run_scenario(self.scenario,
                                  listeners=(state, record, *self.listeners, self._hold_start),
                                  operator=self.operator, on_tick=self._pace,
                                  config=self.config)
            self.result = result
            state.finished(record.finish(result))
        except Exception as err:  # shown on the page, never a silent thread death
            state.status, state.reason = "error", f"{type(err).__name__}: {err}"

    def _new_record(self) -> RunRecord:
        c = self.config
        return RunRecord(self.scenario, c.strategy, str(c.rules or SHIPPED[0]), c.seed)

    def _hold_start(self, event: Event) -> None:
        """Before the first tick (the scene drawn, the tree's shape out): wait for Start."""
        if event.kind == "tree_shape":
            self.pacer.before_start()

    def restart(self) -> None:
        """End the run under way (halted) and start the same run afresh, held if it was."""
        run = self._threads[1] if len(self._threads) > 1 else None
        self.operator.stop("the console restarted the run")
        self.operator.quit()
        self.pacer.close()
        if run is not None:
            run.join(timeout=30)
        held = self.paused or not self.pacer.started
        self.pacer = Pacer(self.pacer.speed, held=held)
        self.operator, self.state, self.result = Operator(), ConsoleState(), None
        self.record = self._new_record()
        for listener in self.listeners:
            reset = getattr(listener, "reset", None)
            if callable(reset):
                reset()
        thread = threading.Thread(target=self._run, daemon=True, name="console-run")
        thread.start()
        self._threads[1:] = [thread]

    def download(self, what: str) -> tuple[str, str, bytes]:
        """(file name, content type, bytes) of the run's log, recording or MCAP."""
        if what == "mcap":
            return "rex_run.mcap", "application/octet-stream", self.record.mcap_bytes(self.result)
        if what == "log":
            return "rex_run.jsonl", "application/x-ndjson", self.record.log_bytes(self.result)
        return "rex_run.html", "text/html; charset=utf-8", self.record.html_bytes(self.result)

    def _serve(self, sockets: list[Any], ready: threading.Event) -> None:
        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        self._loop = loop
        self._server = tornado.httpserver.HTTPServer(self.app(),
                                                     max_body_size=API_BODY_MAX_BYTES)
        self._server.add_sockets(sockets)
        ready.set()
        loop.run_forever()
        loop.close()

    def start(self, port: int = 0) -> int:
        """Serve on 127.0.0.1:`port` (0: a free one) and start the run; the port."""
        sockets = tornado.netutil.bind_sockets(port, address=HOST)
        self.port = sockets[0].getsockname()[1]
        ready = threading.Event()
        web = threading.Thread(target=self._serve, args=(sockets, ready), daemon=True,
                               name="console-web")
        web.start()
        ready.wait(5)
        run = threading.Thread(target=self._run, daemon=True, name="console-run")
        run.start()
        self._threads = [web, run]
        return self.port

    def stop(self) -> None:
        """End the run (halted if it was waiting) and the web server; idempotent."""
        self._closing.set()
        self.pacer.close()
        if not self.operator.stop_requested:
            self.operator.stop("the console closed")
        self.operator.quit()  # after stop(), which clears a pending Resume
        loop, server = self._loop, self._server
        if loop is not None and server is not None and loop.is_running():
            async def close() -> None:
                server.stop()
                await server.close_all_connections()
                loop.stop()
            with contextlib.suppress(RuntimeError):
                asyncio.run_coroutine_threadsafe(close(), loop)
        for thread in self._threads:
            thread.join(timeout=10)
        for listener in self.listeners:
            closer = getattr(listener, "close", None)
            if callable(closer):
                closer()
        self._loop = self._server = None
