"""`python -m rex_bt.viz.meshcat_server --parent PID`: meshcat's server on 127.0.0.1 only.

meshcat 0.3.2's `meshcat.servers.zmqserver` binds its ZeroMQ socket to tcp://127.0.0.1 but
calls `app.listen(port)` for the web server, which listens on every interface (0.0.0.0 and
[::]); it has no option for the web host. This runs the same bridge with `listen` bound to
127.0.0.1, and dies with the process that started it (PR_SET_PDEATHSIG).
"""

from __future__ import annotations

import argparse
import contextlib
from typing import Any

HOST = "127.0.0.1"


def _local_bridge() -> Any:
    """Meshcat's ZMQWebSocketBridge class with its web server on 127.0.0.1."""
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LocalBridge(ZMQWebSocketBridge):
        def make_app(self) -> Any:
            app = super().make_app()
            listen = app.listen

            def listen_local(port: int, **kwargs: Any) -> Any:
                kwargs["address"] = HOST
                return listen(port, **kwargs)

            app.listen = listen_local
            return app

    return LocalBridge


def main() -> None:
    """Serve until killed; print the two URLs first, as meshcat's own server does."""
    from rex_bt.run.lifetime import die_with_parent

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--parent", type=int, default=None, help="exit when this process does")
    args = parser.parse_args()
    die_with_parent(args.parent)
    bridge = _local_bridge()(host=HOST)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    with contextlib.suppress(KeyboardInterrupt):
        bridge.run()


if __name__ == "__main__":
    main()
