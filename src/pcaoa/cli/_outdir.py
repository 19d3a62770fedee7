"""Output folders that never mix two runs: a lock, a private staging folder and a manifest.

``pcaoa plan --out DIR`` (one vehicle or a fleet) writes through :class:`RunFolder`:

1. ``DIR/.pcaoa.lock`` is created exclusively and holds the PID and the run id. A second run on
   the same folder is refused while that PID lives; a lock whose PID is gone (a run killed with
   ``kill -9``) is stale and taken over. (On Windows, where a PID cannot be probed safely, a lock
   younger than a day counts as live.)
2. Every file of the run is written into ``DIR/.pcaoa-run-<run id>/``.
3. :meth:`RunFolder.commit` removes the previous run's manifest (``DIR/run.json``) and the files
   this command owns (:data:`OWNED`: plan.json, plan.html, the figures, mission files), moves the
   new files into ``DIR`` and writes the new manifest last: ``{"run_id", "files"}``.

A run that fails or is killed before :meth:`~RunFolder.commit` leaves the previous run as it
was (plus a staging folder that the next run removes). ``plan.json`` carries the same
``run_id`` as the manifest; :func:`check_run` (``view``, ``export``) warns when they disagree,
i.e. when the folder holds files of different runs.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import sys
import time
import uuid
from fnmatch import fnmatch
from pathlib import Path
from typing import Any

from . import CliError

__all__ = ["RunFolder", "check_run", "LOCK_NAME", "MANIFEST_NAME", "OWNED"]

LOCK_NAME = ".pcaoa.lock"
MANIFEST_NAME = "run.json"
_STAGE_PREFIX = ".pcaoa-run-"
#: the files ``pcaoa plan`` writes into its folder (a new run replaces all of them, so no old mission stays
#: beside a new plan.json)
OWNED = ("plan.json", "plan.html", "plan.png", "topview.png", "profile.png", "convergence.png", "fleet3d.png",
         "fleet_topview.png", "separation.png", "plan.plan", "plan.waypoints", "plan.geojson", "plan.kml",
         "plan-*.plan", "plan-*.waypoints", "plan-*.geojson", "plan-*.kml")


#: the locks this process holds (a second run in the same process, e.g. a thread, is refused too)
_HELD: set[str] = set()


def _alive(pid: int, lock: Path | None = None) -> bool:
    if pid <= 0:
        return False
    if os.name == "nt":  # os.kill(pid, 0) would terminate the process there: a lock younger than a day is live
        try:
            return lock is not None and time.time() - lock.stat().st_mtime < 86400
        except OSError:
            return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


class RunFolder:
    """The output folder of one run (see the module doc); use as a context manager.

    Parameters
    ----------
    out
        The folder (created if needed).
    """

    def __init__(self, out: str | Path) -> None:
        self.out = Path(out)
        self.run_id = uuid.uuid4().hex[:16]
        self.stage = self.out / f"{_STAGE_PREFIX}{self.run_id}"
        self._lock = self.out / LOCK_NAME
        self._locked = False
        self._made = False

    def __enter__(self) -> RunFolder:
        if self.out.exists() and not self.out.is_dir():
            raise CliError(f"--out {self.out} is a file; give a folder")
        self._made = not self.out.exists()  # removed again if the run leaves it empty (refused up front)
        self.out.mkdir(parents=True, exist_ok=True)
        self._acquire()
        for old in self.out.glob(f"{_STAGE_PREFIX}*"):  # left by a run that was killed
            shutil.rmtree(old, ignore_errors=True)
        self.stage.mkdir()
        return self

    def __exit__(self, *exc: Any) -> None:
        shutil.rmtree(self.stage, ignore_errors=True)
        if self._locked:
            _HELD.discard(str(self._lock.resolve()))
            with contextlib.suppress(OSError):
                self._lock.unlink()
            self._locked = False
        if self._made:
            with contextlib.suppress(OSError):  # only an empty folder: rmdir refuses anything else
                self.out.rmdir()

    def _acquire(self) -> None:
        text = f"{os.getpid()} {self.run_id}\n"
        for _ in range(2):
            try:
                fd = os.open(self._lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                try:
                    pid = int(self._lock.read_text(encoding="utf-8").split()[0])
                except (OSError, ValueError, IndexError):
                    pid = -1
                mine = pid == os.getpid()
                if (mine and str(self._lock.resolve()) in _HELD) or (not mine and _alive(pid, self._lock)):
                    raise CliError(f"{self.out} is being written by another pcaoa run (PID {pid}, lock "
                                   f"{self._lock}); wait for it to finish or use another --out") from None
                with contextlib.suppress(OSError):  # stale: its process is gone
                    self._lock.unlink()
                continue
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(text)
            self._locked = True
            _HELD.add(str(self._lock.resolve()))
            return
        raise CliError(f"cannot lock {self.out} ({self._lock} keeps reappearing); use another --out")

    def commit(self) -> list[Path]:
        """Replace the previous run's files by this run's; returns the files now in the folder."""
        with contextlib.suppress(OSError):
            (self.out / MANIFEST_NAME).unlink()
        for f in self.out.iterdir():
            if f.is_file() and any(fnmatch(f.name, pat) for pat in OWNED):
                f.unlink()
        files = []
        for f in sorted(self.stage.iterdir()):
            target = self.out / f.name
            os.replace(f, target)
            files.append(target)
        manifest = {"run_id": self.run_id, "files": [f.name for f in files]}
        tmp = self.stage / MANIFEST_NAME
        tmp.write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
        os.replace(tmp, self.out / MANIFEST_NAME)
        return files


def check_run(plan_path: str | Path, doc: dict[str, Any]) -> None:
    """Warn on stderr when ``plan.json``'s run id is not the one of its folder's manifest (mixed runs)."""
    run_id = doc.get("run_id")
    manifest = Path(plan_path).parent / MANIFEST_NAME
    if run_id is None or not manifest.is_file():
        return
    try:
        other = json.loads(manifest.read_text(encoding="utf-8")).get("run_id")
    except (OSError, ValueError, AttributeError):
        other = None
    if other != run_id:
        print(f"pcaoa: warning: {plan_path} is from run {run_id} but {manifest} names run {other}: the folder "
              "holds files of different runs; re-plan into an empty --out", file=sys.stderr)
