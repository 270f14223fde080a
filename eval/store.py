"""The results store: one SQLite database (stdlib sqlite3, WAL mode) under the output folder.

One row per finished run, keyed by (task, protocol, preset, method, seed, config hash), written in one
transaction when the run ends: a run killed midway leaves nothing, and the same sweep run again skips
what is done. A file with another schema version, or one that is not a database, is an error and is
never written to.
"""

from __future__ import annotations

import json
import sqlite3
from dataclasses import dataclass
from pathlib import Path

SCHEMA_VERSION = 1
FILENAME = "results.sqlite"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs (
    task TEXT NOT NULL,
    protocol TEXT NOT NULL,
    preset TEXT NOT NULL,
    method TEXT NOT NULL,
    seed INTEGER NOT NULL,
    config_hash TEXT NOT NULL,
    metrics TEXT NOT NULL,      -- JSON
    episodes TEXT NOT NULL,     -- JSON: per task (goal), the per-episode records
    config TEXT NOT NULL,       -- JSON
    provenance TEXT NOT NULL,   -- JSON: package versions, env id and version, git commit
    wall_seconds REAL NOT NULL,
    finished_at TEXT NOT NULL,
    PRIMARY KEY (task, protocol, preset, method, seed, config_hash)
);
"""


class StoreError(RuntimeError):
    """The store cannot be used (wrong schema version, corrupt file); the file was left untouched."""


@dataclass(frozen=True)
class RunKey:
    task: str
    protocol: str
    preset: str
    method: str
    seed: int
    config_hash: str


class ResultsStore:
    def __init__(self, directory):
        directory = Path(directory)
        if directory.exists() and not directory.is_dir():
            raise ValueError(f"--out {directory} is a file; it must be a directory (it is created if missing)")
        directory.mkdir(parents=True, exist_ok=True)
        self.path = directory / FILENAME
        existed = self.path.exists() and self.path.stat().st_size > 0
        try:
            self._db = sqlite3.connect(self.path)
            if existed:
                self._check_version()
            self._db.execute("PRAGMA journal_mode=WAL")
            with self._db:
                self._db.executescript(_SCHEMA)
                self._db.execute("INSERT OR IGNORE INTO meta VALUES ('schema_version', ?)", (str(SCHEMA_VERSION),))
        except sqlite3.DatabaseError as error:
            raise StoreError(f"{self.path} is not a readable results store ({error}); it was left untouched; "
                             "move it away or pick another --out") from error

    def _check_version(self) -> None:
        try:
            row = self._db.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        except sqlite3.DatabaseError as error:
            self._db.close()
            raise StoreError(f"{self.path} is not a results store ({error}); it was left untouched") from error
        if row is None or row[0] != str(SCHEMA_VERSION):
            self._db.close()
            found = None if row is None else row[0]
            raise StoreError(f"{self.path} has schema version {found}, this dsaa-bench writes {SCHEMA_VERSION}; "
                             "it was left untouched; use another --out or an older dsaa-bench")

    def close(self) -> None:
        self._db.close()

    def has(self, key: RunKey) -> bool:
        row = self._db.execute("SELECT 1 FROM runs WHERE task=? AND protocol=? AND preset=? AND method=? AND seed=? "
                               "AND config_hash=?", _key_tuple(key)).fetchone()
        return row is not None

    def put(self, key: RunKey, record: dict) -> None:
        """Writes one finished run in one transaction (an existing identical key is kept, not duplicated)."""
        with self._db:
            self._db.execute(
                "INSERT OR IGNORE INTO runs VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, datetime('now'))",
                (*_key_tuple(key), json.dumps(record["metrics"]), json.dumps(record["episodes"]),
                 json.dumps(record["config"]), json.dumps(record["provenance"]), float(record["wall_seconds"])))

    def config_hashes(self) -> dict[tuple[str, str, str, str], set[str]]:
        """(task, protocol, preset, method) -> the config hashes stored for it; reads the keys only."""
        hashes: dict[tuple[str, str, str, str], set[str]] = {}
        for task, protocol, preset, method, digest in self._db.execute(
                "SELECT task, protocol, preset, method, config_hash FROM runs"):
            hashes.setdefault((task, protocol, preset, method), set()).add(digest)
        return hashes

    def runs(self) -> list[dict]:
        """Every stored run as a dict (JSON columns decoded), in key order."""
        cursor = self._db.execute("SELECT * FROM runs ORDER BY task, protocol, preset, method, seed, config_hash")
        names = [c[0] for c in cursor.description]
        rows = []
        for values in cursor.fetchall():
            row = dict(zip(names, values))
            for column in ("metrics", "episodes", "config", "provenance"):
                row[column] = json.loads(row[column])
            rows.append(row)
        return rows


def _key_tuple(key: RunKey) -> tuple:
    return (key.task, key.protocol, key.preset, key.method, int(key.seed), key.config_hash)
