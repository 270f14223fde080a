"""Run archives: an experiment's runs as one compressed JSON-lines file, the data the report is made from.

    docs/archives/arm2d_hard.jsonl.gz

The first line is the header (`kind: "archive"`: the experiment's name, the schema version, and for
archives converted from older exports a note and what the published report recorded of the machine and
wall times). Each further line is one record, sorted by its key:

- `run`: one finished `eval.run` run, exactly as the results store holds it (task, protocol, preset,
  method, seed, config hash, metrics, every episode, config, provenance with the commit and the CPU,
  wall seconds, finish time) plus `arm`, the experiment's name for the method's setting (`dsaa_walk_only`
  is DSAA with `walk.epsilon=1`). `into_store` writes runs back into a store, so a sweep resumes from an
  archive on a machine that never ran it.
- `abstraction`: one `agents.dsaa.abstraction` run of an abstraction sweep (its configuration name, seed
  and metrics.json).
- `table`: rows a deterministic computation produced (Figure 1's exact SR distances, a probe's rows).
- `text`: the printed output of a diagnostic command, verbatim, with the command.

The file is written deterministically (gzip with no timestamp, keys sorted), so the same runs give the
same bytes and a diff of an archive shows a real change. Records converted from the exports of
dsaa-bench 0.1 before 2026-12-19 hold what those exports kept: a run's `config` and `wall_seconds` are
null there and its provenance names the export it came from; the header says so.
"""

from __future__ import annotations

import gzip
import io
import json
from pathlib import Path

from eval.store import ResultsStore, RunKey

SCHEMA_VERSION = 1
KINDS = ("run", "abstraction", "table", "text")
RUN_KEY = ("task", "protocol", "preset", "arm", "seed")


class ArchiveError(ValueError):
    """An archive that cannot be read or merged: the message names the file and the record."""


def record_key(record: dict) -> tuple:
    """What identifies a record within an archive: two records with one key are one record."""
    kind = record["kind"]
    if kind == "run":
        return (kind, *(record[f] for f in RUN_KEY))
    if kind == "abstraction":
        return (kind, record["config"], record["seed"])
    return (kind, record["name"])


def _sort_key(record: dict) -> tuple:
    return tuple((0, part) if isinstance(part, int) else (1, str(part)) for part in record_key(record))


def write(path, experiment: str, records: list[dict], note: str | None = None, recorded: dict | None = None) -> Path:
    """Writes the records (any order; a key twice is an error) as one archive, deterministically.
    `recorded`: what is known of the runs but not in their records (a converted archive's machine and
    wall times, from the report that published them)."""
    path = Path(path)
    seen: dict[tuple, dict] = {}
    for record in records:
        if record.get("kind") not in KINDS:
            raise ArchiveError(f"{path}: a record of kind {record.get('kind')!r}; valid kinds: {', '.join(KINDS)}")
        key = record_key(record)
        if key in seen and seen[key] != record:
            raise ArchiveError(f"{path}: two different records for {key}; an archive holds each run once")
        seen[key] = record
    header = {"kind": "archive", "experiment": experiment, "schema_version": SCHEMA_VERSION, "note": note,
              "recorded": recorded}
    lines = [json.dumps(header, sort_keys=True)]
    lines += [json.dumps(seen[key], sort_keys=True) for key in sorted(seen, key=lambda k: _sort_key(seen[k]))]
    path.parent.mkdir(parents=True, exist_ok=True)
    buffer = io.BytesIO()
    with gzip.GzipFile(fileobj=buffer, mode="wb", mtime=0, filename="", compresslevel=9) as handle:
        handle.write(("\n".join(lines) + "\n").encode())
    path.write_bytes(buffer.getvalue())
    return path


def read(path) -> tuple[dict, list[dict]]:
    """(header, records) of one archive; a file that is not one is an error naming it."""
    path = Path(path)
    if not path.exists():
        raise ArchiveError(f"no run archive at {path}")
    try:
        lines = gzip.decompress(path.read_bytes()).decode().splitlines()
        items = [json.loads(line) for line in lines if line]
    except (OSError, EOFError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ArchiveError(f"{path} is not a run archive ({error})") from error
    if not items or items[0].get("kind") != "archive":
        raise ArchiveError(f"{path} is not a run archive: its first line is not an archive header")
    header = items[0]
    if header.get("schema_version") != SCHEMA_VERSION:
        raise ArchiveError(f"{path} has schema version {header.get('schema_version')}, this dsaa-bench reads "
                           f"{SCHEMA_VERSION}")
    return header, items[1:]


def runs_of(path) -> list[dict]:
    """The archive's `run` records as pooling and the leaderboard read them: `method` is the arm's label
    (so that two settings of one method stand side by side), `source` the file."""
    _, records = read(path)
    return [{**record, "method": record["arm"], "base_method": record["method"], "source": str(path)}
            for record in records if record["kind"] == "run"]


def run_record(run: dict, arm: str) -> dict:
    """A results store's run (`ResultsStore.runs()`) as an archive record under the experiment's arm."""
    fields = ("task", "protocol", "preset", "method", "seed", "config_hash", "metrics", "episodes", "config",
              "provenance", "wall_seconds", "finished_at")
    return {"kind": "run", "arm": arm, **{name: run[name] for name in fields}}


def merged(old: list[dict], new: list[dict], path) -> list[dict]:
    """The union of two record lists; the same key with other content is an error (a run made twice with
    different results, e.g. on another kind of CPU, must not silently replace the archived one)."""
    by_key = {record_key(r): r for r in old}
    for record in new:
        key = record_key(record)
        if key in by_key and by_key[key] != record:
            if record["kind"] == "run" and _same_run(by_key[key], record):
                continue  # only the finish time or wall time differ: the same run, resumed from the archive
            raise ArchiveError(f"{path}: {key} is archived with other results than the store's; a rerun that "
                               "does not repeat the archived run is a finding, not an update: archive it under "
                               "another experiment or remove the archived record by hand")
        by_key.setdefault(key, record)
    return list(by_key.values())


def _same_run(a: dict, b: dict) -> bool:
    ignored = ("finished_at", "wall_seconds", "provenance")
    if any(a[k] != b[k] for k in a if k not in ignored):
        return False
    keep = lambda p: {k: v for k, v in p.items() if k not in ("git_commit", "cpu", "artifacts")}  # noqa: E731
    return keep(a["provenance"]) == keep(b["provenance"])


def into_store(path, directory) -> int:
    """Writes the archive's runs into the results store under `directory` (created); returns how many.
    A run converted from an old export lacks what a store row needs (its config, its wall time): that is
    an error (such runs are pooled from the archive, and `eval.experiments run` skips their seeds)."""
    _, records = read(path)
    runs = [r for r in records if r["kind"] == "run"]
    converted = [r for r in runs if not r.get("config_hash") or r.get("config") is None]
    if converted:
        r = converted[0]
        raise ArchiveError(f"{path}: {len(converted)} runs (e.g. {r['method']} seed {r['seed']} on {r['task']}) were "
                           "converted from exports that kept no config; they can be pooled from the archive but "
                           "not loaded into a store")
    store = ResultsStore(directory)
    try:
        for r in runs:
            store.put(RunKey(r["task"], r["protocol"], r["preset"], r["method"], r["seed"], r["config_hash"]), r)
    finally:
        store.close()
    return len(runs)
