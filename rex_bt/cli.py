"""The `rex` command: thin; each subcommand lives in `rex_bt.commands.<name>`."""

from __future__ import annotations

import argparse
import errno
import importlib
import os
import sys
from collections.abc import Sequence
from typing import NoReturn

from rex_bt.errors import RexError, printable
from robot.errors import RobotError

# Each module exposes `register(subparsers)`, which adds its parser and sets `func(args) -> int`.
COMMAND_MODULES = (
    "validate",
    "new_world",
    "reach",
    "run",
    "tree",
    "compare",
    "campaign",
    "console",
)
# The module behind each command name, so `rex run` imports run's module and not the other
# seven (a campaign's or a console's imports cost a run ~0.1 s of start-up for nothing).
MODULE_OF_COMMAND = {"new-world": "new_world", "report": "run"}


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line (and exit status 2), like ours."""

    def error(self, message: str) -> NoReturn:
        """Print `rex <command>: <message>` and a pointer to --help; exit 2."""
        self.exit(2, f"{self.prog}: {printable(message)} (see {self.prog} --help)\n")


def modules_for(argv: Sequence[str] | None) -> tuple[str, ...]:
    """The command modules a command line needs: the one it names, else all (help, errors)."""
    args = sys.argv[1:] if argv is None else list(argv)
    if args:
        name = MODULE_OF_COMMAND.get(args[0], args[0])
        if name in COMMAND_MODULES:
            return (name,)
    return COMMAND_MODULES


def package_version() -> str:
    """The installed distribution's version (`unknown` when run from an uninstalled tree)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("rex-bt")
    except PackageNotFoundError:
        return "unknown"


class _VersionAction(argparse.Action):
    """`--version`: the version is looked up only when asked (importlib.metadata is slow)."""

    def __init__(self, option_strings: Sequence[str], dest: str = argparse.SUPPRESS,
                 default: str = argparse.SUPPRESS, help: str | None = None) -> None:
        super().__init__(option_strings, dest=dest, default=default, nargs=0,
                         help=help or "show program's version number and exit")

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> None:
        parser._print_message(f"rex {package_version()}\n", sys.stdout)
        parser.exit()


def build_parser(modules: Sequence[str] = COMMAND_MODULES) -> argparse.ArgumentParser:
    """The command line of the given command modules (all by default) that are present."""
    parser = OneLineParser(prog="rex", description="REX Monitor/Controller")
    parser.add_argument("--version", action=_VersionAction)
    sub = parser.add_subparsers(dest="command", required=True)
    for name in modules:
        try:
            module = importlib.import_module(f"rex_bt.commands.{name}")
        except ModuleNotFoundError as err:
            if err.name == f"rex_bt.commands.{name}":
                continue
            raise
        module.register(sub)
    return parser


def _quiet_stdout() -> None:
    """The reader of our stdout left (`rex compare --json | head -1`): drop what is left quietly."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
    sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - keeps interpreter exit quiet


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: parse, run, and turn our errors into one line and exit status 2.

    Besides our own errors: a closed stdout pipe ends quietly (status 0); a write that fails
    (`--log /dev/full`), nesting too deep for the parser, or memory running out is one line.
    """
    args = build_parser(modules_for(argv)).parse_args(argv)
    try:
        return int(args.func(args))
    except (RexError, RobotError) as err:
        # one line, whatever it quotes, with a quoted name's control and bidi characters shown
        print(f"rex: {printable(' '.join(str(err).split()))}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        _quiet_stdout()
        return 0
    except KeyboardInterrupt:
        print("rex: interrupted", file=sys.stderr)
        return 130
    except RecursionError:
        print("rex: the input is nested too deeply to read (RecursionError)", file=sys.stderr)
        return 2
    except MemoryError:
        print("rex: out of memory (the input asks for more than this machine has)",
              file=sys.stderr)
        return 2
    except OSError as err:
        if err.errno not in _FILE_ERRNOS:
            raise
        where = f"{printable(str(err.filename))}: " if err.filename else ""
        print(f"rex: {where}cannot write or read: {err.strerror or err}", file=sys.stderr)
        return 2


# A file operation the user's paths caused (full disk, a read-only or /proc file, a missing
# folder); anything else is a bug and keeps its traceback.
_FILE_ERRNOS = {errno.ENOSPC, errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOENT, errno.EISDIR,
                errno.ENOTDIR, errno.EIO, errno.EINVAL, errno.EFBIG, errno.EDQUOT, errno.ENXIO,
                errno.EEXIST}


if __name__ == "__main__":
    sys.exit(main())
