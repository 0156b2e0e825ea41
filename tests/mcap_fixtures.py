"""One paper run recorded both ways (--log and --mcap), and the MCAP decoded with its schemas."""

from __future__ import annotations

import json
from collections import defaultdict
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import pytest

from rex_bt.record.log import LogWriter, RunLog, make_header, read_log
from rex_bt.record.results import RunResult
from rex_bt.run.runner import PAPER_EXAMPLE, run_scenario
from rex_bt.viz.mcap_sink import McapSink
from rex_bt.world.scenario import load_scenario

_TYPES: dict[str, tuple[type, ...]] = {
    "number": (int, float), "integer": (int,), "string": (str,), "array": (list,),
    "object": (dict,), "null": (type(None),)}


def _fits(value: Any, kind: str | list[str]) -> bool:
    """A JSON value is of the schema's type (or one of its types); a bool is no number."""
    kinds = [kind] if isinstance(kind, str) else kind
    return not isinstance(value, bool) and any(isinstance(value, _TYPES[k]) for k in kinds)


@dataclass(frozen=True)
class Message:
    """One decoded message: its topic, schema name, log time [ns] and decoded value."""

    topic: str
    schema: str
    log_time_ns: int
    value: Any


@dataclass(frozen=True)
class Recorded:
    """A run's log as read back, its MCAP decoded, and the ground as the run left it."""

    log: RunLog
    log_path: Path
    mcap_path: Path
    messages: tuple[Message, ...]
    ground: Any
    result: RunResult

    def on(self, topic: str) -> list[Message]:
        """The messages of one topic, in file order."""
        return [m for m in self.messages if m.topic == topic]

    def counts(self) -> dict[str, int]:
        """Messages per topic."""
        out: dict[str, int] = defaultdict(int)
        for m in self.messages:
            out[m.topic] += 1
        return dict(out)


def _json_decoder_factory() -> Any:
    from mcap.decoder import DecoderFactory

    class JsonSchemaDecoders(DecoderFactory):  # type: ignore[misc]
        """Decodes JSON messages and checks every property against its channel's JSON schema."""

        def decoder_for(self, message_encoding: str, schema: Any) -> Any:
            if message_encoding != "json" or schema is None or schema.encoding != "jsonschema":
                return None
            properties = json.loads(schema.data)["properties"]

            def decode(data: bytes) -> Any:
                value = json.loads(data)
                assert isinstance(value, dict)
                for key, item in value.items():
                    assert key in properties, (schema.name, key)
                    assert _fits(item, properties[key]["type"]), (schema.name, key, item)
                return value

            return decode

    return JsonSchemaDecoders()


def decode_mcap(path: Path) -> tuple[Message, ...]:
    """Every message of the file decoded with its schema (protobuf: Foxglove's; JSON: checked)."""
    reader_mod = pytest.importorskip("mcap.reader", reason="pip install mcap")
    protobuf = pytest.importorskip("mcap_protobuf.decoder",
                                   reason="pip install mcap-protobuf-support")
    out: list[Message] = []
    with path.open("rb") as f:
        reader = reader_mod.make_reader(
            f, decoder_factories=[protobuf.DecoderFactory(), _json_decoder_factory()])
        for schema, channel, message, value in reader.iter_decoded_messages(log_time_order=False):
            out.append(Message(channel.topic, schema.name, message.log_time, value))
    return tuple(out)


class _Ground:
    """Keeps the ground the run attaches (to compare the final soil with)."""

    ground: Any = None

    def __call__(self, event: Any) -> None:
        """Events are not needed."""

    def attach(self, *, ground: Any, **_: Any) -> None:
        """Keep the ground."""
        self.ground = ground


def record_paper_run(folder: Path) -> Recorded:
    """Run the paper's example with --log and --mcap listeners; read both back."""
    scenario = load_scenario(PAPER_EXAMPLE)
    header = make_header("worlds/paper_example.yaml", "volume", "paper1985", 0,
                         site=asdict(scenario.site))
    log_path, mcap_path = folder / "run.jsonl", folder / "run.mcap"
    writer, sink, keep = LogWriter(log_path, header), McapSink(mcap_path, header), _Ground()
    result = run_scenario(scenario, listeners=(writer, sink, keep))
    writer.close(result)
    sink.close(result)
    return Recorded(read_log(log_path), log_path, mcap_path, decode_mcap(mcap_path),
                    keep.ground, result)
