"""The MCAP file's topics: Foxglove's schemas where one fits, named JSON schemas elsewhere.

Each topic is one channel in a `Context` of its own, so two recordings in one process (the
console's and a test's) never share a channel.

- /tf (foxglove.FrameTransforms): the arm's joint frames, each in its parent's, site-rooted
- /rex/joint_states (foxglove.JointStates): joint positions [rad, m] at each motion sample
- /rex/scene/<site|truth|belief|domains|soil|trail|closest|robot> (foxglove.SceneUpdate):
  one namespace each (`rex_bt.viz.mcap_world`, `mcap_arm`)
- /rex/steps (foxglove.Log): the listing's steps
- /rex/events (foxglove.Log): every other event but ticks and the tree's status and shape
- /rex/tree (rex.TreeStatus, JSON): per tick the root's status, the running leaf, the counts,
  every node's status letter and the running nodes' names
- /rex/tree_shape (rex.TreeShape, JSON): the tree's nodes, once
- /rex/plot/<clearance|gas|removed|tool> (rex.*, JSON): time series for a Plot panel
- /rex/record (rex.LogLine, JSON): the `rex run --log` lines, one message each
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from foxglove import Channel, Context, Schema
from foxglove.channels import (
    FrameTransformsChannel,
    JointStatesChannel,
    LogChannel,
    SceneUpdateChannel,
)

from rex_bt.viz.mcap_read import RECORD_TOPIC

SCENES = ("site", "truth", "belief", "domains", "soil", "trail", "closest", "robot")

_NUMBER, _STRING, _INT = {"type": "number"}, {"type": "string"}, {"type": "integer"}
JSON_SCHEMAS: dict[str, tuple[str, dict[str, Any]]] = {  # topic -> (schema name, properties)
    "/rex/tree": ("rex.TreeStatus", {
        "tick": _INT, "t_s": _NUMBER, "status": _STRING, "tip": _STRING, "clips": _INT,
        "passed": _INT, "extensions": _INT,
        "nodes": {"type": "string", "description": "R/S/F/I per node, pre-order"},
        "running": {"type": "array", "items": _STRING},
        "feedback": {"type": "object", "additionalProperties": _STRING}}),
    "/rex/tree_shape": ("rex.TreeShape", {"nodes": {"type": "array", "items": {"type": "object"}}}),
    "/rex/plot/clearance": ("rex.Clearance", {
        "clearance_m": _NUMBER, "closest_m": _NUMBER, "object": _STRING}),
    "/rex/plot/gas": ("rex.Gas", {"gas_ppm": _NUMBER}),
    "/rex/plot/removed": ("rex.Removed", {"removed_m3": _NUMBER, "pass_m3": _NUMBER}),
    "/rex/plot/tool": ("rex.Tool", {"tool": _STRING, "tool_index": _INT, "working": _INT}),
    RECORD_TOPIC: ("rex.LogLine", {  # the header, tick and result lines (`rex_bt.record.log`)
        "type": _STRING, "format": _STRING, "log_version": _INT, "version": _STRING,
        "world": _STRING, "strategy": _STRING, "rulebook": _STRING,
        "rules": {"type": ["string", "null"]}, "seed": _INT,
        "site": {"type": ["object", "null"]}, "tick": _INT, "t_s": _NUMBER,
        "events": {"type": "array", "items": {"type": "object"}}, "result": {"type": "object"}}),
}


def _json_channel(topic: str, context: Context) -> Channel:
    name, properties = JSON_SCHEMAS[topic]
    schema = {"type": "object", "title": name, "properties": properties}
    data = json.dumps(schema, sort_keys=True).encode("utf-8")
    return Channel(topic, schema=Schema(name=name, encoding="jsonschema", data=data),
                   message_encoding="json", context=context)


@dataclass(frozen=True)
class Topics:
    """The channels of one recording."""

    tf: FrameTransformsChannel
    joints: JointStatesChannel
    steps: LogChannel
    events: LogChannel
    scenes: dict[str, SceneUpdateChannel]
    json: dict[str, Channel]

    @classmethod
    def open(cls, context: Context) -> Topics:
        """Create every channel in `context`."""
        return cls(
            tf=FrameTransformsChannel("/tf", context=context),
            joints=JointStatesChannel("/rex/joint_states", context=context),
            steps=LogChannel("/rex/steps", context=context),
            events=LogChannel("/rex/events", context=context),
            scenes={name: SceneUpdateChannel(f"/rex/scene/{name}", context=context)
                    for name in SCENES},
            json={topic: _json_channel(topic, context) for topic in JSON_SCHEMAS},
        )

    def write_json(self, topic: str, doc: dict[str, Any], log_time_ns: int) -> None:
        """Log `doc` on a JSON topic (keys sorted, so a run's file is the same bytes each time)."""
        text = json.dumps(doc, sort_keys=True, separators=(",", ":"), allow_nan=False)
        self.json[topic].log(text.encode("utf-8"), log_time=log_time_ns)
