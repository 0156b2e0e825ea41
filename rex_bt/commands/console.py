"""`rex console [WORLD]`: the operator console on http://127.0.0.1:PORT/ (Stop, Resume, 3-D)."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

DEFAULT_PORT = 8765


def register(subparsers: Any) -> None:
    """Add `rex console`."""
    from rex_bt.commands.arg_types import PORT, SEED, positive, rules_help
    from rex_bt.commands.safety_options import add_safety_arguments
    from rex_bt.console.pacing import SPEED_MAX_X, SPEED_MIN_X

    parser = subparsers.add_parser("console", help="serve the operator console on 127.0.0.1",
                                   description=__doc__)
    parser.add_argument("world", nargs="?", default=None, help="world file (default: the paper's)")
    parser.add_argument("--port", type=PORT, default=DEFAULT_PORT,
                        help=f"port on 127.0.0.1 (default {DEFAULT_PORT}; 0 picks a free one)")
    parser.add_argument("--strategy", default=None,
                        help="element | sequence | volume (default volume; on --resume, saved)")
    parser.add_argument("--rules", metavar="FILE", default=None, help=rules_help())
    parser.add_argument("--seed", type=SEED, default=None,
                        help="sensor noise seed (default 0; on --resume, the saved run's)")
    parser.add_argument("--speed", type=positive(SPEED_MIN_X, SPEED_MAX_X), default=60.0,
                        help="simulated seconds per wall-clock second (default 60; the page's "
                        f"range, {SPEED_MIN_X:g} to {SPEED_MAX_X:g})")
    parser.add_argument("--no-view", action="store_true", help="no meshcat server")
    parser.add_argument("--paused", action="store_true",
                        help="wait for Start (or Tick) on the page before the first tick")
    add_safety_arguments(parser)
    parser.set_defaults(func=console)


def console(args: argparse.Namespace) -> int:
    """Start meshcat, the run and the page; serve until Ctrl-C (every input checked first)."""
    from rex_bt.commands.run import check_run_outputs, resolve_world
    from rex_bt.commands.safety_options import apply_safety_arguments
    from rex_bt.console.app import ConsoleRun
    from rex_bt.knowledge.rulebook import load_rulebook
    from rex_bt.run.config import DEFAULT_STRATEGY, check_strategy
    from rex_bt.world.scenario import load_scenario

    check_strategy(args.strategy or DEFAULT_STRATEGY)  # before the port and the world
    if args.resume is None:
        load_rulebook(args.rules)  # a bad rulebook is one line here, not a page showing an error
    _check_port_free(args.port)
    world = None if args.resume and args.world is None else resolve_world(args.world)
    check_run_outputs(args, world)
    scenario, config = apply_safety_arguments(
        args, None if world is None else load_scenario(world.path))
    if args.no_view:
        return _serve(ConsoleRun(scenario, speed=args.speed, config=config,
                                 paused=args.paused), args.port)
    from rex_bt.console.view import ConsoleView
    from rex_bt.viz.live import LiveServer

    with LiveServer() as live:
        assert live.vis is not None
        run = ConsoleRun(scenario, viewer_url=live.url, listeners=(ConsoleView(live.vis),),
                         speed=args.speed, config=config, paused=args.paused)
        return _serve(run, args.port)


def _check_port_free(port: int) -> None:
    """Refuse a port already in use on 127.0.0.1 before the run or meshcat starts."""
    import errno
    import socket

    from rex_bt.errors import RexError

    if port == 0:
        return
    probe = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        probe.bind(("127.0.0.1", port))
    except OSError as err:
        why = "in use" if err.errno == errno.EADDRINUSE else (err.strerror or str(err))
        raise RexError(f"--port {port}: cannot listen on 127.0.0.1:{port} ({why}); "
                       "pick another port or 0 for a free one") from None
    finally:
        probe.close()


def _serve(run: Any, port: int) -> int:
    bound = run.start(port)
    assert bound == run.port
    print(f"REX console on {run.url} (Ctrl-C to quit)", file=sys.stderr, flush=True)
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        pass
    finally:
        run.stop()
    return 0
