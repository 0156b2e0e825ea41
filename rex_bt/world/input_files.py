"""Reading any input file (world, rulebook, log, state): regular files, a size cap, bounded YAML.

YAML is parsed with its node and depth limits applied while it is composed, not after.

`/dev/zero`, `/dev/urandom`, a FIFO or a directory is refused by `os.stat` before anything is read
(so nothing blocks or fills memory), and a file larger than its cap is refused from its size alone.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Any

import yaml

from rex_bt.errors import RexError

MB = 1024 * 1024
MAX_WORLD_BYTES = 4 * MB  # a world file is a few kB; 4 MB leaves room for long comments
MAX_RULEBOOK_BYTES = 4 * MB
MAX_LOG_BYTES = 16 * MB  # the paper run logs 0.33 MB; 50 times that reads in seconds, < 1 GB
MAX_YAML_NODES = 20_000  # a world file is a few hundred nodes; far more is a bomb, not a world
MAX_YAML_DEPTH = 50  # a world nests 5 deep


class InputFileError(RexError):
    """An input file is not a readable regular file of acceptable size."""

    def __init__(self, path: str, what: str, found: str):
        self.path, self.what, self.found = path, what, found
        super().__init__(f"{path}: (file): expected {what}, found {found}")


def _kind_of(mode: int) -> str:
    """Name a non-regular file type for 'found ...'."""
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def read_input_bytes(path: str | Path, what: str, max_bytes: int) -> bytes:
    """Return the bytes of the regular file `path`, at most `max_bytes`, or InputFileError.

    `what` names the file for the message ("a world file"). The size is checked before reading and
    the read itself is bounded, so a file that grows while being read is refused too.
    """
    name = str(path)
    if name == "":
        raise InputFileError("''", what, "an empty path")
    try:
        info = os.stat(name)
    except FileNotFoundError:
        existing = f"an existing {what.removeprefix('a ')}"
        raise InputFileError(name, existing, "no such file") from None
    except OSError as err:
        raise InputFileError(name, f"a readable {what.removeprefix('a ')}",
                             f"an unreadable path ({err.strerror})") from None
    if not stat.S_ISREG(info.st_mode):
        kind = _kind_of(info.st_mode)
        raise InputFileError(name, what, kind if stat.S_ISDIR(info.st_mode) else
                             f"{kind}, not a regular file")
    limit = f"{what} of at most {max_bytes / MB:g} MB"
    if info.st_size > max_bytes:
        raise InputFileError(name, limit, f"{info.st_size / MB:.1f} MB")
    try:
        with open(name, "rb") as handle:
            raw = handle.read(max_bytes + 1)
    except OSError as err:
        raise InputFileError(name, f"a readable {what.removeprefix('a ')}",
                             f"an unreadable file ({err.strerror})") from None
    if len(raw) > max_bytes:
        raise InputFileError(name, limit, "a file that grew past the limit while read")
    return raw


class YamlLimitError(yaml.YAMLError):
    """The YAML has more nodes, or deeper nesting, than an input file may (raised composing)."""

    def __init__(self, problem: str, line: int):
        self.problem, self.line = problem, line
        super().__init__(f"{problem} (line {line})")


class LimitedLoader(yaml.SafeLoader):
    """SafeLoader that counts nodes (aliases too) and nesting as it composes, and stops at a limit.

    The limits are checked in `compose_node`, before a node's children are built, so a 3 M-item
    list is refused after MAX_YAML_NODES nodes rather than after PyYAML has built all of it.
    Implicit timestamps are off: input files hold no dates, and bad ones crash the constructor.
    """

    max_nodes = MAX_YAML_NODES
    max_depth = MAX_YAML_DEPTH

    def __init__(self, stream: str) -> None:
        check_yaml_limits(stream, self.max_nodes, self.max_depth)
        super().__init__(stream)
        self._nodes = 0
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        """Compose one node, counting it and its depth first."""
        self._nodes += 1
        line = self.peek_event().start_mark.line + 1
        if self._nodes > self.max_nodes:
            raise YamlLimitError(f"more than {self.max_nodes} YAML nodes", line)
        if self._depth >= self.max_depth:
            raise YamlLimitError(f"YAML nested deeper than {self.max_depth} levels", line)
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


LimitedLoader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag != "tag:yaml.org,2002:timestamp"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}


_OPENS = (yaml.SequenceStartEvent, yaml.MappingStartEvent)
_CLOSES = (yaml.SequenceEndEvent, yaml.MappingEndEvent)
_NODES = (yaml.ScalarEvent, yaml.AliasEvent, *_OPENS)


def check_yaml_limits(text: str, max_nodes: int = MAX_YAML_NODES,
                      max_depth: int = MAX_YAML_DEPTH) -> None:
    """Refuse YAML over the node or depth limit from libyaml's event stream, fast (C speed).

    PyYAML's own composer is pure Python (~10 us a node), so a 3 M-item list would take seconds
    even to reach the limit; libyaml's parser reaches it in milliseconds. Syntax errors are left
    to the full parse, which words them. Without libyaml, LimitedLoader's own count still holds.
    """
    if not getattr(yaml, "__with_libyaml__", False):
        return
    nodes = depth = 0
    try:
        for event in yaml.parse(text, Loader=yaml.CSafeLoader):
            line = event.start_mark.line + 1 if event.start_mark is not None else 1
            if isinstance(event, _NODES):
                nodes += 1
                if nodes > max_nodes:
                    raise YamlLimitError(f"more than {max_nodes} YAML nodes", line)
            if isinstance(event, _OPENS):
                depth += 1
                if depth > max_depth:
                    raise YamlLimitError(f"YAML nested deeper than {max_depth} levels", line)
            elif isinstance(event, _CLOSES):
                depth -= 1
    except YamlLimitError:
        raise
    except yaml.MarkedYAMLError as err:  # libyaml's own nesting limit (1000) is ours too
        if "nesting depth" in str(err.problem):
            mark = err.problem_mark
            raise YamlLimitError(f"YAML nested deeper than {max_depth} levels",
                                 mark.line + 1 if mark is not None else 1) from None
    except yaml.YAMLError:
        return


_WITH_LIBYAML = bool(getattr(yaml, "__with_libyaml__", False))
_CBase: Any = yaml.CSafeLoader if _WITH_LIBYAML else yaml.SafeLoader


class CLimitedLoader(_CBase):
    """libyaml's SafeLoader (about 20 times faster than PyYAML's own), after the same limits."""

    def __init__(self, stream: str) -> None:
        check_yaml_limits(stream)
        super().__init__(stream)


CLimitedLoader.yaml_implicit_resolvers = LimitedLoader.yaml_implicit_resolvers


def compose_limited(text: str) -> tuple[Any, Any]:
    """Return (loader, root node) of `text` within the limits; the caller disposes the loader.

    libyaml composes when present; on any YAML error the text is composed again by PyYAML,
    whose messages (and marks) are the ones users see.
    """
    if _WITH_LIBYAML:
        fast = CLimitedLoader(text)
        try:
            return fast, fast.get_single_node()
        except YamlLimitError:
            fast.dispose()
            raise
        except yaml.YAMLError:
            fast.dispose()
    loader = LimitedLoader(text)
    try:
        return loader, loader.get_single_node()
    except BaseException:
        loader.dispose()
        raise


def decode_text(raw: bytes, name: str) -> str:
    """Decode UTF-8 or raise InputFileError naming the first bad byte."""
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as err:
        found = f"undecodable byte 0x{raw[err.start]:02x} at offset {err.start}"
        raise InputFileError(name, "UTF-8 text", found) from None


def safe_load_limited(text: str) -> Any:
    """`yaml.safe_load` with the node and depth limits of LimitedLoader (raises yaml.YAMLError)."""
    loader = LimitedLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()
