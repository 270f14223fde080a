"""Pool runs from several results stores, or from the exports committed with a report, into one leaderboard.

Seeds of one sweep are often run in several sittings or on several machines (`eval.run --first-seed K`
starts a sweep at seed K). `python -m eval.leaderboard --runs A B --out C` pools the stores A and B;
`--exports DIR` adds an export folder instead of a store (its `per_episode.csv`, `per_iteration.csv` and
`leaderboard.md`, as `eval.leaderboard` writes them), for seeds whose store is on another machine or gone.
An export holds what the reward tasks' leaderboard is computed from, so pooling an export gives the same
files as pooling the store it came from (tests/test_eval.py checks this); goal tasks' exports hold only
the per-goal scores, so they are refused: pool their stores.

A source written `DIR:METHOD[,METHOD...]` gives only those methods' runs, for a source that also holds
runs the pool must not take: e.g. the soft-Q seeds of a store whose DSAA ran with other `--set` overrides
(`--exports docs/results/arm10_easy_beta2:soft_q`). A folder whose own name has a colon is taken whole.
`METHOD=LABEL` in that list renames the method's runs to LABEL in the pool, and their overrides with it
(`dsaa.walk.epsilon=1` becomes `LABEL.walk.epsilon=1`), so that two configs of one method, an ablation,
stand side by side in one leaderboard: `--exports A:dsaa B:dsaa=dsaa_walk_only` compares A's DSAA with B's,
and the probability of improvement is then A's DSAA's against B's.

`seeds` (`eval.leaderboard --seeds`) keeps only those seeds' runs, and every method of the pool must have
each of them, so that methods whose sources hold different seeds are scored on the same seeds (in an
ablation rerun on some of a store's seeds, against those seeds of the store).

A pool must be one sweep: a run (task, protocol, preset, method, seed) found twice is an error, and so is
a method whose runs differ in their `--set` overrides or, between stores, in their config hash. An export
keeps the overrides and the config hashes (in its leaderboard.md), so a change of the defaults between two
versions of dsaa-bench is caught when exports are pooled, except for exports written before 2026-12-16,
whose leaderboard.md names no hashes: pool those only with exports of their own version.
"""

from __future__ import annotations

import csv
import re
from collections import defaultdict
from pathlib import Path

from eval.store import FILENAME, ResultsStore

RUN_FIELDS = ("task", "protocol", "preset", "method", "seed")
OVERRIDES_PREFIX = "Not the defaults: these runs were made with `--set "  # eval.leaderboard.write_markdown's line


HASHES_PREFIX = "Config hashes (eval.run's, one config per method): "  # its line of each method's config hash
HASH_ENTRY = re.compile(r"(\S+) on (\S+) \((\S+), (\S+)\) `([^`]+)`")


def overrides_line(overrides) -> str:
    return OVERRIDES_PREFIX + " --set ".join(overrides) + "`."


def hashes_line(hashes: dict) -> str:
    """{(task, protocol, preset, method): config hash} as one line of leaderboard.md, which load_export reads."""
    return HASHES_PREFIX + "; ".join(f"{method} on {task} ({protocol}, {preset}) `{digest}`"
                                     for (task, protocol, preset, method), digest in sorted(hashes.items())) + "."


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


def _value(text: str):
    """A CSV cell back to the Python value that eval.leaderboard wrote (str() of a bool, an int or a float)."""
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _read_rows(path: Path) -> list[dict]:
    with path.open(newline="") as handle:
        return [{key: _value(value) for key, value in row.items()} for row in csv.DictReader(handle)]


def _export_overrides(folder: Path) -> list[str]:
    lines = [line for line in (folder / "leaderboard.md").read_text().splitlines() if line.startswith(OVERRIDES_PREFIX)]
    if not lines:
        return []
    return lines[0][len(OVERRIDES_PREFIX):-len("`.")].split(" --set ")


def _export_hashes(folder: Path) -> dict:
    """The config hashes an export's leaderboard.md names ({} for exports written before it named them)."""
    lines = [line for line in (folder / "leaderboard.md").read_text().splitlines() if line.startswith(HASHES_PREFIX)]
    if not lines:
        return {}
    return {(task, protocol, preset, method): digest
            for method, task, protocol, preset, digest in HASH_ENTRY.findall(lines[0][len(HASHES_PREFIX):])}


def load_export(folder) -> list[dict]:
    """The runs of an export folder of a reward task, rebuilt as the store holds them (the fields the
    leaderboard reads: the episodes, the metrics computed from them, the iterations and the overrides)."""
    folder = Path(folder)
    if (folder / "per_goal.csv").exists():
        raise ValueError(f"{folder} is an export of a goal task, whose per-goal scores are not the whole run; "
                         "pool its results store with --runs instead")
    for name in ("per_episode.csv", "leaderboard.md"):
        if not (folder / name).exists():
            raise ValueError(f"{folder} is not an export of eval.leaderboard: it has no {name}")
    episodes, iterations = defaultdict(list), defaultdict(list)
    for row in _read_rows(folder / "per_episode.csv"):
        episodes[tuple(row[f] for f in RUN_FIELDS)].append(row)
    if (folder / "per_iteration.csv").exists():
        for row in _read_rows(folder / "per_iteration.csv"):
            iterations[tuple(row[f] for f in RUN_FIELDS)].append({k: v for k, v in row.items() if k not in RUN_FIELDS})
    overrides, hashes = _export_overrides(folder), _export_hashes(folder)
    runs = []
    for key, rows in episodes.items():
        if [row["episode"] for row in rows] != list(range(1, len(rows) + 1)):
            raise ValueError(f"{folder}/per_episode.csv: the episodes of {dict(zip(RUN_FIELDS, key))} are not 1 to "
                             f"{len(rows)} in order")
        records = [{name: row[name] for name in ("env_steps", "episode_return", "success", "options_run",
                                                 "option_successes")} for row in rows]
        returns = [float(record["episode_return"]) for record in records]
        first = next((record["env_steps"] for record in records if record["success"]), None)
        method = key[3]
        runs.append({**dict(zip(RUN_FIELDS, key)), "config_hash": hashes.get(key[:4]), "source": str(folder),
                     "metrics": {"return": returns, "final_return": returns[-1], "steps_to_first_success": first},
                     "episodes": [records],
                     "provenance": {"overrides": [o for o in overrides if o.startswith(method + ".")],
                                    "pretrain": {"iterations": iterations.get(key, [])}}})
    return runs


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


def split_source(source: str) -> tuple[str, list[str] | None]:
    """`DIR` -> (DIR, None); `DIR:METHOD[,METHOD...]` -> (DIR, the methods), unless DIR:... is itself a folder.
    A method may be written METHOD=LABEL (see the module docstring)."""
    folder, _, names = source.rpartition(":")
    if not folder or Path(source).exists():
        return source, None
    return folder, [name for name in names.split(",") if name]


def _method_and_label(source: str, name: str) -> tuple[str, str]:
    method, equals, label = name.partition("=")
    if equals and not (label.replace("_", "").isalnum() and label.isascii()):
        raise ValueError(f"{source}: the label {label!r} of {method!r} must be letters, digits and underscores")
    return method, label or method


def _relabelled(run: dict, label: str) -> dict:
    """The run under another method name, its overrides with it (METHOD.FIELD=V -> LABEL.FIELD=V)."""
    provenance = dict(run["provenance"])
    provenance["overrides"] = [label + text[len(run["method"]):] for text in provenance.get("overrides", [])]
    return {**run, "method": label, "provenance": provenance}


def _selected(source: str, load) -> list[dict]:
    """The runs of one source, `DIR` or `DIR:METHOD[=LABEL][,...]` (see the module docstring)."""
    folder, names = split_source(source)
    runs = load(folder)
    if names is None:
        return runs
    held = sorted({run["method"] for run in runs})
    if not names:
        raise ValueError(f"{source} names no method after the colon; {folder} holds {', '.join(held) or 'no runs'}")
    pairs = [_method_and_label(source, name) for name in names]
    labels = dict(pairs)
    if len(labels) < len(pairs):
        raise ValueError(f"{source} names a method twice; a method's runs go into the pool under one name")
    missing = [name for name in labels if name not in held]
    if missing:
        raise ValueError(f"{source}: {folder} has no runs of {', '.join(map(repr, missing))}; it holds "
                         f"{', '.join(held) or 'no runs'}")
    return [_relabelled(run, labels[run["method"]]) for run in runs if run["method"] in labels]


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


def pooled_runs(stores=(), exports=(), seeds=None) -> list[dict]:
    runs = [run for source in stores for run in _selected(source, load_store)]
    runs += [run for source in exports for run in _selected(source, load_export)]
    check_one_sweep(runs)
    return runs if seeds is None else _of_seeds(runs, seeds)
