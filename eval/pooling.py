"""Pool runs from several results stores and run archives into one leaderboard.

Seeds of one sweep are often run in several sittings or on several machines (`eval.run --first-seed K`
starts a sweep at seed K). `python -m eval.leaderboard --runs A B --out C` pools the stores A and B;
`--archives FILE` adds a committed run archive (docs/archives/*.jsonl.gz, eval/archive.py), whose runs
are named by their arm (`dsaa_walk_only` for DSAA with `--set dsaa.walk.epsilon=1`), so that two
settings of one method stand side by side.

`seeds` (`eval.leaderboard --seeds`) keeps only those seeds' runs, and every method of the pool must have
each of them, so that methods whose sources hold different seeds are scored on the same seeds.

A pool must be one sweep: a run (task, protocol, preset, method, seed) found twice is an error, and so is
a method whose runs differ in their `--set` overrides or in their config hash.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

from eval import archive
from eval.store import FILENAME, ResultsStore

RUN_FIELDS = ("task", "protocol", "preset", "method", "seed")


def load_store(directory) -> list[dict]:
    directory = Path(directory)
    if not (directory / FILENAME).exists():
        raise ValueError(f"no results store in {directory} (expected {directory / FILENAME})")
    store = ResultsStore(directory)
    try:
        runs = store.runs()
    finally:
        store.close()
    return [{**run, "source": str(directory)} for run in runs]


def check_one_sweep(runs: list[dict]) -> None:
    """A run twice, or a method with two configs, is an error that names them (see the module docstring)."""
    groups = defaultdict(list)
    for run in runs:
        groups[tuple(run[f] for f in RUN_FIELDS[:4])].append(run)
    for key, group in groups.items():
        name = f"{key[3]} of {key[0]} ({key[1]} protocol, {key[2]} preset)"
        settings = {tuple(run["provenance"].get("overrides", [])) for run in group}
        if len(settings) > 1:
            raise ValueError(f"{name} was run with different --set overrides in the pool: "
                             + "; ".join(", ".join(s) or "none" for s in sorted(settings)))
        hashes = {run["config_hash"] for run in group} - {None}
        if len(hashes) > 1:
            raise ValueError(f"{name} has runs of {len(hashes)} configs in the pool (hashes "
                             f"{', '.join(sorted(hashes))}); pool runs of one config")
    seen = {}
    for run in runs:
        key = tuple(run[f] for f in RUN_FIELDS)
        if key in seen:
            raise ValueError(f"run {dict(zip(RUN_FIELDS, key))} is in both {seen[key]} and {run['source']}; "
                             "pool each run once")
        seen[key] = run["source"]


def _of_seeds(runs: list[dict], seeds) -> list[dict]:
    """Only the runs of these seeds; every method (of each task, protocol and preset) must have each one."""
    wanted = sorted(set(seeds))
    held = defaultdict(set)
    for run in runs:
        held[tuple(run[f] for f in RUN_FIELDS[:4])].add(run["seed"])
    for key, found in sorted(held.items()):
        missing = [seed for seed in wanted if seed not in found]
        if missing:
            raise ValueError(f"{key[3]} of {key[0]} has no run of seed {', '.join(map(str, missing))} in the pool "
                             f"(it has seeds {', '.join(map(str, sorted(found)))}); --seeds asks every method for "
                             f"each of {', '.join(map(str, wanted))}")
    return [run for run in runs if run["seed"] in wanted]


def pooled_runs(stores=(), archives=(), seeds=None, extra=()) -> list[dict]:
    """The union of the stores', the archives' and `extra` runs (one sweep, see above), of `seeds` only."""
    runs = [run for source in stores for run in load_store(source)]
    runs += [run for source in archives for run in archive.runs_of(source)]
    runs += list(extra)
    check_one_sweep(runs)
    return runs if seeds is None else _of_seeds(runs, seeds)
