"""Mutation testing of the safety-critical modules, by hand (not CI): `python bench/mutation.py`.

Needs `pip install -e '.[mutation]'` (mutmut 3). Each module group is mutated in its own scratch
copy of the project, with only the tests that mirror it selected, so a mutant runs seconds of
tests rather than the whole suite. A group's mutants are sampled (seeded, so the same sample comes
back) when there are more than `--sample`; `--sample 0` runs them all (hours on 2 cores).

    python bench/mutation.py                       # every group, 40 mutants each (60 knowledge)
    python bench/mutation.py ik motion --sample 60 # two groups, a bigger sample
    python bench/mutation.py --names survivors.txt # re-run given mutants (e.g. last survivors)
    python bench/mutation.py --source /tmp/old     # score another checkout (e.g. before a change)

It prints each group's score (killed / non-equivalent; `bench/mutation_equivalent.txt` lists
the mutants judged equivalent, with why) and every surviving mutant's name; `--out FILE`
writes the same as JSON. Show one mutant's diff with `cd <scratch>/<group> && mutmut show NAME`.
Shared settings (mutation types, pytest options) come from pyproject's [tool.mutmut].
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import random
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCRATCH = Path("/tmp/rex-mutation")
COPIED = ("rex_bt", "robot", "tests", "urdf", "worlds", "pyproject.toml")
# group -> (files to mutate, the tests that mirror them). Whole-run tests (test_runner,
# test_cli_run) are left out: a surviving mutant would run them all, minutes each on 2 cores.
GROUPS: dict[str, tuple[list[str], list[str]]] = {
    "knowledge": (
        ["rex_bt/knowledge/*"],
        ["test_knowledge_planning.py", "test_knowledge_margins.py", "test_knowledge_selp.py",
         "test_knowledge_rulebook.py", "test_knowledge_evaluation.py", "test_knowledge_trench.py",
         "test_knowledge_keyhole.py", "test_fallbacks.py", "test_strategies.py",
         "test_knowledge_inactive.py"],
    ),
    "world_model": (
        ["rex_bt/world_model/model.py"],
        ["test_world_model.py", "test_world_model_merging.py", "test_world_model_map.py",
         "test_knowledge_planning.py", "test_knowledge_margins.py", "test_knowledge_selp.py",
         "test_world_model_views.py"],
    ),
    "metrics": (
        ["rex_bt/sim/metrics.py"],
        ["test_sim_metrics.py", "test_sim_edges.py", "test_sim_site.py", "test_sim_strikes.py",
         "test_faults_parse.py", "test_sim_gas.py"],
    ),
    "sensors": (
        ["rex_bt/sim/sensors.py"],
        ["test_sim_sensors.py", "test_sim_sensor_limits.py", "test_sim_edges.py",
         "test_sim_site.py", "test_sim_determinism.py", "test_sim_realistic.py",
         "test_sim_strikes.py", "test_sim_sensor_noise.py"],
    ),
    "clearance": (
        ["robot/clearance.py"],
        ["test_robot_clearance.py", "test_robot_clearance_rules.py", "test_robot_tolerances.py",
         "test_robot_motion.py", "test_robot_tools.py", "test_robot_approach.py",
         "test_robot_clearance_edges.py"],
    ),
    "motion": (
        ["robot/motion.py"],
        ["test_robot_motion.py", "test_robot_tolerances.py", "test_robot_approach.py",
         "test_robot_blend.py", "test_robot_posture.py", "test_robot_motion_edges.py",
         "test_robot_motion_limits.py"],
    ),
    "ik": (
        ["robot/ik.py"],
        ["test_robot_ik.py", "test_robot_tolerances.py", "test_robot_reach.py",
         "test_robot_posture.py", "test_robot_motion.py", "test_robot_ik_edges.py"],
    ),
    "safety": (
        ["rex_bt/safety/*"],
        ["test_safety_guards.py", "test_safety_zones.py", "test_safety_halts.py",
         "test_runner_faults.py", "test_trees.py", "test_faults_parse.py"],
    ),
    "strategies": (
        ["rex_bt/strategies.py"],
        ["test_strategies.py", "test_safety_zones.py", "test_strategies_order.py"],
    ),
}
# Mutants sampled per group by default: at least 40, more where a group has many modules.
DEFAULT_SAMPLE = {"knowledge": 60}
SAMPLE = 40
# Mutants judged equivalent (same behaviour, or only slower), with why: left out of the score.
EQUIVALENT = Path(__file__).with_name("mutation_equivalent.txt")
# A pattern no mutant matches: mutmut generates the mutants, records which tests reach which
# function, then stops (it refuses an empty filter), so the sample can be drawn from every name.
_NO_MUTANT = "__index_only__*"


def _toml_value(value: object) -> str:
    return json.dumps(value)  # strings, lists of strings, numbers and booleans are the same


def _prepare(source: Path, group: str) -> Path:
    """A scratch copy of `source` whose [tool.mutmut] mutates `group` with its mirror tests."""
    where = SCRATCH / group
    shutil.rmtree(where, ignore_errors=True)
    where.mkdir(parents=True)
    ignore = shutil.ignore_patterns("__pycache__", "mutants", "*.pyc")
    for name in COPIED:
        src = source / name
        if src.is_dir():
            shutil.copytree(src, where / name, ignore=ignore)
        else:
            shutil.copy2(src, where / name)
    text = (where / "pyproject.toml").read_text()
    settings = tomllib.loads(text).get("tool", {}).get("mutmut", {})
    head = text.split("[tool.mutmut]")[0]
    files, tests = GROUPS[group]
    present = [f"tests/{t}" for t in tests if (where / "tests" / t).exists()]
    settings["only_mutate"] = files
    settings["pytest_add_cli_args_test_selection"] = present
    body = "\n".join(f"{k} = {_toml_value(v)}" for k, v in settings.items())
    (where / "pyproject.toml").write_text(f"{head}[tool.mutmut]\n{body}\n")
    return where


def _mutmut(where: Path, args: list[str], max_children: int) -> None:
    cmd = [str(Path(sys.executable).parent / "mutmut"), "run", "--max-children",
           str(max_children), *args]
    done = subprocess.run(cmd, cwd=where, capture_output=True, text=True, check=False)
    indexing = args == [_NO_MUTANT] and "nothing matches" in done.stdout + done.stderr
    if done.returncode != 0 and not indexing:  # indexing stops once the mutants are known
        tail = (done.stdout + done.stderr)[-2000:]
        raise SystemExit(f"mutmut failed in {where} ({done.returncode}):\n{tail}")


def _statuses(where: Path) -> dict[str, str]:
    out = subprocess.run([str(Path(sys.executable).parent / "mutmut"), "results", "--all",
                          "true"], cwd=where, capture_output=True, text=True, check=True).stdout
    pairs = (line.strip().rsplit(": ", 1) for line in out.splitlines() if ": " in line)
    return {name: status for name, status in pairs}


def _in_group(name: str, group: str) -> bool:
    modules = [f.removesuffix(".py").removesuffix("*").replace("/", ".") for f in GROUPS[group][0]]
    return any(fnmatch.fnmatch(name, f"{m}*") for m in modules)


def equivalent_mutants(path: Path = EQUIVALENT) -> dict[str, str]:
    """The mutants judged equivalent, name -> why (`NAME  # why` lines; `#` lines are comments)."""
    if not path.exists():
        return {}
    out = {}
    for line in path.read_text().splitlines():
        name, _, why = line.partition("#")
        if name.strip():
            out[name.strip()] = why.strip()
    return out


def run_group(
    source: Path, group: str, sample: int, seed: int, max_children: int, names: set[str] | None
) -> dict[str, object]:
    """Mutate one group and return its score (killed / non-equivalent) and survivors."""
    where = _prepare(source, group)
    _mutmut(where, [_NO_MUTANT], max_children)
    every = sorted(n for n in _statuses(where) if _in_group(n, group))
    if names is not None:
        chosen = [n for n in every if n in names]
    elif sample and len(every) > sample:
        chosen = sorted(random.Random(f"{seed}:{group}").sample(every, sample))
    else:
        chosen = every
    if chosen:
        _mutmut(where, chosen, max_children)
    status = _statuses(where)
    got = {n: status[n] for n in chosen}
    equivalent = {n: why for n, why in equivalent_mutants().items() if n in got}
    # A timeout is a mutant that made the tests hang, a segfault one that crashed them (coal
    # given no shape): both caught, as mutmut itself counts a timeout.
    killed = sorted(n for n, s in got.items() if s in ("killed", "timeout", "segfault"))
    survivors = sorted(n for n, s in got.items() if n not in killed and n not in equivalent)
    scored = len(chosen) - len([n for n in equivalent if n not in killed])
    return {
        "group": group,
        "mutants": len(every),
        "run": len(chosen),
        "equivalent": {n: why for n, why in equivalent.items() if n not in killed},
        "killed": len(killed),
        "non_equivalent": scored,
        "score_pct": round(100.0 * len(killed) / scored, 1) if scored else None,
        "survivors": {n: got[n] for n in survivors},
        "scratch": str(where),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("groups", nargs="*", help=f"of {', '.join(GROUPS)} (default: all)")
    parser.add_argument("--sample", type=int, default=None,
                        help=f"mutants per group (default {SAMPLE}, knowledge "
                             f"{DEFAULT_SAMPLE['knowledge']}); 0 = all")
    parser.add_argument("--seed", type=int, default=16)
    parser.add_argument("--max-children", type=int, default=2)
    parser.add_argument("--names", type=Path, help="file of mutant names to run (one a line)")
    parser.add_argument("--source", type=Path, default=ROOT, help="project checkout to score")
    parser.add_argument("--out", type=Path, help="write the results as JSON")
    args = parser.parse_args()
    unknown = sorted(set(args.groups) - set(GROUPS))
    if unknown:
        parser.error(f"unknown group {', '.join(unknown)}; expected one of {', '.join(GROUPS)}")
    names = set(args.names.read_text().split()) if args.names else None
    results = []
    for group in args.groups or list(GROUPS):
        try:
            sample = DEFAULT_SAMPLE.get(group, SAMPLE) if args.sample is None else args.sample
            res = run_group(args.source.resolve(), group, sample, args.seed,
                            args.max_children, names)
        except SystemExit as err:  # one group's failure (e.g. its clean run) leaves the others
            print(f"{group:12s} not scored: {err}", flush=True)
            continue
        results.append(res)
        print(f"{group:12s} {res['killed']:>4}/{res['non_equivalent']:<4} non-equivalent killed "
              f"({res['score_pct']} %); {res['run']} run of {res['mutants']} mutants, "
              f"{len(res['equivalent'])} equivalent", flush=True)  # type: ignore[arg-type]
        for name, status in res["survivors"].items():  # type: ignore[attr-defined]
            print(f"    {status:10s} {name}", flush=True)
    if args.out:
        args.out.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
