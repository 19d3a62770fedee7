"""Embedded SQLite storage of finished runs (SPEC §8).

One row per finished run, written and committed as soon as the run returns, in
WAL mode: an interrupted experiment (Ctrl-C, ``kill -9``) loses nothing that had
finished, and re-running the same command skips every stored run.

Only the process that drives an experiment writes; workers return rows.
"""

from __future__ import annotations

import json
import math
import sqlite3
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..errors import PcaoaError

__all__ = ["SCHEMA_VERSION", "RUN_COLUMNS", "TIMING_COLUMNS", "ResultStore", "StoreError"]

#: bump when the ``runs`` table changes; older databases are refused with a clear message
#: (version 1, without the ``extra`` column, is upgraded in place)
SCHEMA_VERSION = 2

#: columns of the ``runs`` table, in order, with their SQL types
RUN_COLUMNS: tuple[tuple[str, str], ...] = (
    ("run_key", "TEXT PRIMARY KEY"),  # JSON of the run's identity (RunSpec.key)
    ("algorithm", "TEXT NOT NULL"),
    ("variant", "TEXT NOT NULL"),  # '' when the algorithm has no variants
    ("label", "TEXT NOT NULL"),  # algorithm[variant] as shown in reports
    ("function", "TEXT NOT NULL"),
    ("dim", "INTEGER NOT NULL"),
    ("transform", "TEXT NOT NULL"),
    ("run", "INTEGER NOT NULL"),
    ("protocol", "TEXT NOT NULL"),
    ("max_iter", "INTEGER"),
    ("max_evals", "INTEGER"),
    ("master", "INTEGER NOT NULL"),
    ("seed_keys", "TEXT NOT NULL"),  # JSON list: the SeedSequence spawn key
    ("params", "TEXT NOT NULL"),  # JSON: every parameter the optimizer ran with
    ("x", "TEXT NOT NULL"),  # JSON list: best point
    ("f", "REAL"),  # best objective value
    ("f_star", "REAL"),  # known optimum value, NULL when unknown
    ("error", "REAL"),  # f - f* (< 1e-8 -> 0), NULL when f* is unknown
    ("nfev", "INTEGER NOT NULL"),
    ("nit", "INTEGER NOT NULL"),
    ("time_s", "REAL NOT NULL"),
    ("message", "TEXT NOT NULL"),
    ("history", "TEXT NOT NULL"),  # JSON {"nit": [...], "nfev": [...], "best": [...]}
    ("finished_at", "REAL NOT NULL"),  # POSIX time the row was written
    # JSON object: what an experiment kind records beyond the common columns (a BBOB run's
    # improvement trace, a UAV plan's length and certificate); '{}' for plain runs
    ("extra", "TEXT NOT NULL DEFAULT '{}'"),
)
#: columns a row may omit when written (they take these values)
OPTIONAL_COLUMNS: dict[str, Any] = {"extra": "{}"}
COLUMN_NAMES: tuple[str, ...] = tuple(c for c, _ in RUN_COLUMNS)
#: columns that legitimately differ between two runs of the same experiment
TIMING_COLUMNS: frozenset[str] = frozenset({"time_s", "finished_at"})


class StoreError(PcaoaError, ValueError):
    """The database cannot be used (damaged, not a pcaoa database, wrong schema, read-only)."""


def _explain(path: Path, exc: BaseException) -> str:
    """One line saying what is wrong with the database at ``path`` and what to do (never delete it)."""
    text = str(exc) or type(exc).__name__
    low = text.lower()
    if "readonly" in low or "read-only" in low or "permission" in low or "unable to open" in low:
        return (f"{path} cannot be opened for writing ({text}); make it (and its folder) writable, "
                "or give --out another folder")
    if "locked" in low or "busy" in low:
        return f"{path} is locked by another process ({text}); wait for it to finish or give --out another folder"
    return (f"{path} is damaged or not a pcaoa results database ({text}); give --out another folder, "
            "or delete the file yourself if its runs are not needed (pcaoa never deletes it)")


@contextmanager
def _guarded(path: Path) -> Iterator[None]:
    try:
        yield
    except sqlite3.Error as exc:
        raise StoreError(_explain(path, exc)) from None


def _encode(value: Any) -> Any:
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


class ResultStore:
    """A SQLite database of finished runs.

    Parameters
    ----------
    path
        Database file; created (with its folder) if missing.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as d:
    ...     with ResultStore(pathlib.Path(d) / "runs.sqlite") as store:
    ...         len(store)
    0
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.is_dir():
            raise StoreError(f"{self.path} is a directory where the results database should be; move it away "
                             "or give --out another folder")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except (FileExistsError, NotADirectoryError):
            raise StoreError(f"{self.path.parent} is not a folder (a file is in the way); give --out another "
                             "folder") from None
        with _guarded(self.path):
            self._con = sqlite3.connect(str(self.path), timeout=30.0)
            try:
                self._con.execute("PRAGMA journal_mode=WAL")
                self._con.execute("PRAGMA synchronous=NORMAL")
                self._init_schema()
                self._check_integrity()
            except BaseException:
                self._con.close()
                raise

    def _check_integrity(self) -> None:
        """Refuse a damaged file or a ``runs`` table that lacks columns, before any run starts."""
        have = {r[1] for r in self._con.execute("PRAGMA table_info(runs)")}
        missing = [c for c in COLUMN_NAMES if c not in have]
        if missing:
            raise StoreError(f"{self.path} is a pcaoa results database whose 'runs' table lacks column(s) "
                             f"{', '.join(missing)}: it was damaged or edited; give --out another folder, or "
                             "delete the file yourself if its runs are not needed")
        status = self._con.execute("PRAGMA quick_check").fetchone()
        if status is None or status[0] != "ok":
            raise StoreError(_explain(self.path, sqlite3.DatabaseError(status[0] if status else "no answer")))
        self._con.execute("SELECT COUNT(*) FROM runs").fetchone()

    # ---------------------------------------------------------------- schema
    def _init_schema(self) -> None:
        con = self._con
        con.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        row = con.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        if row is not None and not str(row[0]).isdigit():
            raise StoreError(f"{self.path} has a damaged schema version {row[0]!r}; give --out another folder")
        if row is None:
            tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
            if "runs" in tables:
                raise StoreError(f"{self.path} has a 'runs' table but no schema version: "
                                 "it was not written by pcaoa; choose another --out folder")
            cols = ", ".join(f"{name} {kind}" for name, kind in RUN_COLUMNS)
            with con:
                con.execute(f"CREATE TABLE runs ({cols})")
                con.execute("CREATE INDEX runs_cell ON runs (label, function, dim, transform)")
                con.execute("INSERT INTO meta VALUES ('schema_version', ?)", (str(SCHEMA_VERSION),))
                from .. import __version__

                con.execute("INSERT INTO meta VALUES ('pcaoa_version', ?)", (__version__,))
        elif int(row[0]) == 1:  # version 2 only added the 'extra' column
            with con:
                con.execute("ALTER TABLE runs ADD COLUMN extra TEXT NOT NULL DEFAULT '{}'")
                con.execute("UPDATE meta SET value = ? WHERE key = 'schema_version'", (str(SCHEMA_VERSION),))
        elif int(row[0]) != SCHEMA_VERSION:
            raise StoreError(
                f"{self.path} uses results schema version {row[0]}, this pcaoa writes version "
                f"{SCHEMA_VERSION}; use another --out folder (or delete the old database)"
            )

    @property
    def schema_version(self) -> int:
        row = self._con.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        return int(row[0])

    def set_meta(self, key: str, value: Any) -> None:
        """Store a JSON-encodable value under ``key`` in the ``meta`` table."""
        with self._con:
            self._con.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, json.dumps(value)))

    def get_meta(self, key: str, default: Any = None) -> Any:
        row = self._con.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        if row is None:
            return default
        try:
            return json.loads(row[0])
        except json.JSONDecodeError:
            return row[0]

    # ------------------------------------------------------------------ rows
    def finished_keys(self) -> set[str]:
        """``run_key`` of every stored run."""
        with _guarded(self.path):
            return {r[0] for r in self._con.execute("SELECT run_key FROM runs")}

    def add(self, row: Mapping[str, Any]) -> None:
        """Write one finished run and commit at once (an existing key is kept)."""
        missing = [c for c in COLUMN_NAMES if c not in row and c not in OPTIONAL_COLUMNS]
        if missing:
            raise KeyError(f"run row lacks column(s) {missing}")
        values = tuple(_encode(row.get(c, OPTIONAL_COLUMNS.get(c))) for c in COLUMN_NAMES)
        marks = ", ".join("?" * len(COLUMN_NAMES))
        with _guarded(self.path), self._con:  # one transaction per row: committed when the block exits
            self._con.execute(f"INSERT OR IGNORE INTO runs ({', '.join(COLUMN_NAMES)}) VALUES ({marks})", values)

    def add_many(self, rows: Iterable[Mapping[str, Any]]) -> None:
        for row in rows:
            self.add(row)

    def rows(self, *, order: bool = True, **where: Any) -> list[dict[str, Any]]:
        """Stored runs as dicts, optionally filtered by equality on columns."""
        return list(self.iter_rows(order=order, **where))

    def iter_rows(self, *, order: bool = True, **where: Any) -> Iterator[dict[str, Any]]:
        bad = [k for k in where if k not in COLUMN_NAMES]
        if bad:
            raise KeyError(f"unknown column(s) {bad}")
        sql = f"SELECT {', '.join(COLUMN_NAMES)} FROM runs"
        if where:
            sql += " WHERE " + " AND ".join(f"{k} = ?" for k in where)
        if order:
            sql += " ORDER BY label, function, dim, transform, protocol, run, run_key"
        with _guarded(self.path):
            for values in self._con.execute(sql, tuple(where.values())):
                yield dict(zip(COLUMN_NAMES, values, strict=True))

    def __len__(self) -> int:
        return int(self._con.execute("SELECT COUNT(*) FROM runs").fetchone()[0])

    # ----------------------------------------------------------- lifecycle
    def close(self) -> None:
        self._con.close()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"ResultStore({str(self.path)!r})"
