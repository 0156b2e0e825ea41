"""What the leaves hand each other goes through the blackboard, each key with declared access."""

from __future__ import annotations

import py_trees
from py_trees.blackboard import Blackboard

from rex_bt.record.events import EventBus
from rex_bt.run.build import build_context
from rex_bt.run.config import RunConfig
from rex_bt.run.trees import blackboard_access, create_rex_tree
from tests.safety_fixtures import paper

HANDED = ("decision", "pieces", "pending", "failure", "attempts", "path")


def test_the_tree_declares_who_writes_and_reads_each_key() -> None:
    """Plans write the decision and its pieces, Operate only reads them, evaluations hand on.

    The evaluations leave the pending plan for the plan leaves, which take it.
    """
    access = blackboard_access(create_rex_tree())
    assert set(HANDED) <= set(access)
    writers, readers = access["decision"]
    assert {"Plan", "RetryWithAlternative", "StopActivity"} == set(writers)
    assert {"Operate", "Evaluate"} == set(readers)
    assert access["pieces"] == (("Plan", "RetryWithAlternative"), ("Operate",))
    assert set(access["pending"][0]) == {"Plan", "Evaluate"}


def test_a_run_registers_the_keys_and_the_context_reads_them_there() -> None:
    """In a run the handed data sit in the run's namespace, registered with their access.

    The context's `decision` and `pieces` are those very values (no second copy).
    """
    ctx, _ = build_context(paper(), RunConfig(), EventBus())
    root = create_rex_tree()
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup(context=ctx)
    names = dict(Blackboard.clients)  # client id -> its leaf's name
    for _ in range(6):  # start, preplan, then the first scan's plan and its operate
        tree.tick()
    ns = ctx.blackboard_ns
    for key in HANDED:
        assert f"{ns}/{key}" in Blackboard.storage
    meta = Blackboard.metadata[f"{ns}/decision"]
    assert {"Plan scan", "Plan primary"} <= {names[u] for u in meta.write}
    assert {"Operate scan", "Evaluate scan"} <= {names[u] for u in meta.read}
    assert ctx.decision is Blackboard.storage[f"{ns}/decision"] and ctx.decision is not None
    assert ctx.decision.activity == "scan"
    assert ctx.pieces is Blackboard.storage[f"{ns}/pieces"] and ctx.pieces


def test_a_run_leaves_no_keys_on_the_process_blackboard() -> None:
    """Runs in one process (a campaign's worker) do not pile their keys up on the blackboard."""
    from pathlib import Path

    from rex_bt.run.runner import run_world

    world = Path(__file__).resolve().parent.parent / "worlds" / "paper_example.yaml"
    run_world(world, RunConfig(rules="paper1985"))
    before = set(Blackboard.storage)
    for _ in range(2):
        assert run_world(world, RunConfig(rules="paper1985")).outcome == "exposed"
    assert set(Blackboard.storage) <= before


def test_a_run_leaves_no_clients_or_key_records_on_the_process_blackboard() -> None:
    """py_trees keeps each client and each key's readers and writers: a run takes its own away.

    Otherwise a campaign worker's blackboard grows by every run's clients (57 on the paper
    example) and its keys' records, for the life of the worker.
    """
    from pathlib import Path

    from rex_bt.run.runner import run_world

    world = Path(__file__).resolve().parent.parent / "worlds" / "paper_example.yaml"
    run_world(world, RunConfig(rules="paper1985"))
    clients, metadata = set(Blackboard.clients), set(Blackboard.metadata)
    users = sum(len(m.read) + len(m.write) + len(m.exclusive) for m in Blackboard.metadata.values())
    for _ in range(2):
        result = run_world(world, RunConfig(rules="paper1985"))
        # what the ground says happened, not only what the supervisor believed
        assert result.outcome == "exposed" and result.stats.target_exposed_pct == 100.0
        assert result.stats.strikes == 0
    assert set(Blackboard.clients) <= clients
    assert set(Blackboard.metadata) <= metadata
    assert sum(len(m.read) + len(m.write) + len(m.exclusive)
               for m in Blackboard.metadata.values()) <= users
