"""The same campaign on the local pool, on a Dask cluster and as single runs gives the same rows."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path
from typing import Any

import pytest

from rex_bt.campaign.execute import ROW_FIELDS
from rex_bt.campaign.plan import world_file_name
from rex_bt.campaign.run import CampaignConfig, run_campaign
from rex_bt.campaign.store import read_jsonl, row_key
from rex_bt.run.config import RunConfig
from rex_bt.run.runner import run_world
from rex_bt.world.scenario import load_scenario
from rex_bt.world.worldgen import generate_world_text

# Generator seeds of a dozen varied worlds (outcomes exposed and unreachable) whose volume runs are
# short with today's runner, so that three executions of the set fit in about 30 s on 2 cores.
SEEDS = (0, 2, 4, 5, 7, 10, 11, 14, 15, 17, 22, 23)


def _without_wall(rows: list[dict[str, Any]]) -> dict[tuple[str, str, str, int], dict[str, Any]]:
    return {row_key(r): {k: v for k, v in r.items() if k != "wall_s"} for r in rows}


@pytest.fixture(scope="module")
def pool_campaign(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[dict[str, Any]]]:
    """Run a dozen random worlds under volume control on a two-process pool: folder and rows."""
    worlds = tmp_path_factory.mktemp("worlds")
    for seed in SEEDS:
        (worlds / world_file_name(seed)).write_text(generate_world_text(seed), encoding="utf-8")
    result = run_campaign(CampaignConfig(out=tmp_path_factory.mktemp("pool"), worlds=worlds,
                                         strategies=("volume",), workers=2, plots=False))
    assert result.ran == len(SEEDS)
    return worlds, result.rows


@pytest.mark.slow
def test_dask_local_cluster_gives_the_pool_rows(
    pool_campaign: tuple[Path, list[dict[str, Any]]], tmp_path: Path
) -> None:
    """Through a two-worker Dask LocalCluster the campaign's rows equal the local pool's."""
    distributed = pytest.importorskip("distributed")
    pool_rows = pool_campaign[1]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=":0") as cluster:
        result = run_campaign(CampaignConfig(out=tmp_path, worlds=pool_campaign[0],
                                             strategies=("volume",),
                                             scheduler=cluster.scheduler_address, plots=False))
    assert len(result.rows) == len(SEEDS)
    assert _without_wall(result.rows) == _without_wall(pool_rows)
    assert _without_wall(read_jsonl(tmp_path / "runs.jsonl")) == _without_wall(pool_rows)


@pytest.mark.slow
def test_pool_rows_are_single_run_world_calls(
    pool_campaign: tuple[Path, list[dict[str, Any]]],
) -> None:
    """Each pool row holds what one `run_world` call of its world returns."""
    worlds, pool_rows = pool_campaign
    assert [row_key(r) for r in pool_rows] == sorted(row_key(r) for r in pool_rows)
    paths = [worlds / row["world"] for row in pool_rows]
    with ProcessPoolExecutor(max_workers=2) as pool:  # single calls, two at a time
        results = list(pool.map(partial(run_world, config=RunConfig(strategy="volume", seed=0)),
                                paths))
    for row, world, result in zip(pool_rows, paths, results, strict=True):
        assert set(row) == set(ROW_FIELDS)
        doc = result.as_json()
        assert row["error"] is None, row["error"]
        assert (row["outcome"], row["reason"], row["rulebook"]) == (
            doc["outcome"], doc["reason"], doc["rulebook"])
        assert {k: row[k] for k in doc["stats"]} == doc["stats"]
        depth = -load_scenario(world).target.bounds.hi[2]
        assert row["target_depth_m"] == pytest.approx(depth, abs=1e-4)
