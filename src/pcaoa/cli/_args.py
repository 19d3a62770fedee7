"""The CLI vocabulary shared by every sub-command, and its argument types.

The same flag means the same thing everywhere (issue 11, item 5):
``--scenario/-s``, ``--algorithm/-a``, ``--seed`` (long only), ``--iterations/-n``,
``--evals``, ``--param/-p KEY=VALUE``, ``--out/-o``, ``--json``, ``--quiet/-q``.
Sub-commands add them with the ``add_*`` helpers below. The argument types check what
can be checked while parsing (argparse turns their errors into one line, exit 2), so
that no work starts on a bad option.
"""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path
from typing import Any

__all__ = [
    "positive_int", "nonnegative_int", "positive_float", "dimension", "int_list", "MAX_DIM", "param", "parse_params",
    "output_dir", "dask_address",
    "check_out_dir",
    "add_scenario", "add_algorithm", "add_seed", "add_iterations", "add_evals", "add_param", "add_out",
    "add_json", "add_quiet",
]


# ------------------------------------------------------------------- types
def _integer(text: str, low: int, what: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
    if value < low:
        raise argparse.ArgumentTypeError(f"expected {what}, got {value}")
    return value


def positive_int(text: str) -> int:
    """An integer >= 1."""
    return _integer(text, 1, "a positive integer")


def nonnegative_int(text: str) -> int:
    """An integer >= 0 (seeds)."""
    return _integer(text, 0, "a non-negative integer")


#: largest dimension the CLI runs (``optimize -d``, ``bench --dims``): a population of 10,000-D points is already
#: seconds per iteration; 1,000,000 would allocate gigabytes and not finish
MAX_DIM = 10_000


def dimension(text: str) -> int:
    """A dimension: an integer in [1, :data:`MAX_DIM`]."""
    d = _integer(text, 1, "a positive integer dimension")
    if d > MAX_DIM:
        raise argparse.ArgumentTypeError(f"dimension {d} is above the limit of {MAX_DIM:,} (a run would not "
                                         "finish); use a smaller one")
    return d


def int_list(text: str, item: Any = None) -> list[int]:
    """A comma-separated list of integers (``item`` checks each; default :func:`positive_int`); no empty items."""
    parts = [t.strip() for t in text.split(",")]
    if not text.strip() or any(not t for t in parts):
        raise argparse.ArgumentTypeError(f"expected a comma-separated list of integers without empty items "
                                         f"(e.g. 2,5,10), got {text!r}")
    return [(item or positive_int)(t) for t in parts]


def positive_float(text: str) -> float:
    """A finite number > 0 (seconds, metres)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text!r}")
    return value


def param(text: str) -> tuple[str, Any]:
    """``KEY=VALUE`` with VALUE parsed as JSON where it can be (``-p pop_size=20``)."""
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got {text!r}")
    try:
        return key, json.loads(value)
    except (json.JSONDecodeError, RecursionError):
        return key, value


def parse_params(items: list[Any]) -> dict[str, Any]:
    """``-p`` values (``(key, value)`` pairs, or ``"KEY=VALUE"`` strings) as a dict."""
    from ..errors import ParameterError

    out: dict[str, Any] = {}
    for item in items:
        if isinstance(item, str):
            try:
                item = param(item)
            except argparse.ArgumentTypeError as exc:
                raise ParameterError(f"--param: {exc}") from None
        key, value = item
        out[key] = value
    return out


def check_out_dir(text: str, flag: str = "--out") -> Path:
    """Refuse an output folder that names an existing file or lies under a file.

    Raises
    ------
    argparse.ArgumentTypeError
        With the path that is in the way.
    """
    if not text or not text.strip():
        raise argparse.ArgumentTypeError(f"{flag} needs a folder name, got an empty string")
    path = Path(text).expanduser()
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text!r} is an existing file, not a folder; give {flag} a folder name")
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise argparse.ArgumentTypeError(
                    f"{text!r} lies under {str(parent)!r}, which is a file; give {flag} a folder elsewhere")
            break
    return path


def output_dir(text: str) -> Path:
    """An ``--out`` folder (see :func:`check_out_dir`)."""
    return check_out_dir(text)


_DASK = re.compile(r"^(?:(?:tcp|tls|ucx|ws|wss)://)?(?:\[[0-9a-fA-F:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})/?$")


def dask_address(text: str) -> str:
    """A Dask scheduler address ``[tcp://]HOST:PORT`` (also ``tls://``, ``ucx://``, ``ws(s)://``)."""
    m = _DASK.match(text.strip())
    if m is None or not 0 < int(m.group(1)) < 65536:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a Dask scheduler address; give tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786")
    return text.strip()


# --------------------------------------------------------------- vocabulary
def add_scenario(p: argparse.ArgumentParser, default: str | None = "paper") -> None:
    """``--scenario/-s``: a preset name or a scenario JSON file."""
    p.add_argument("--scenario", "-s", default=default,
                   help=f"preset name or scenario JSON file (default: {default})")


def add_algorithm(p: argparse.ArgumentParser, default: str | None = "pcaoa", *, many: bool = False,
                  type: Any = None, required: bool = False, dest: str = "algorithm", help: str | None = None) -> None:
    """``--algorithm/-a`` (``many``: a comma-separated list, ``--algorithms`` accepted too)."""
    flags = ("--algorithm", "-a", "--algorithms") if many else ("--algorithm", "-a")
    what = "comma-separated registered names; NAME:authors picks the authors' variant" if many else \
        f"optimizer or planner name (pcaoa list shows them; default: {default})"
    p.add_argument(*flags, dest=dest, default=default, type=type, required=required, help=help or what)


def add_seed(p: argparse.ArgumentParser, default: int = 1, help: str = "random seed") -> None:
    """``--seed`` (long only: ``-s`` is ``--scenario``)."""
    p.add_argument("--seed", type=nonnegative_int, default=default, help=f"{help} (default: {default})")


def add_iterations(p: argparse.ArgumentParser, help: str, *aliases: str) -> None:
    """``--iterations/-n`` (``aliases``: older spellings kept working)."""
    p.add_argument("--iterations", "-n", *aliases, type=positive_int, default=None, help=help)


def add_evals(p: argparse.ArgumentParser, help: str = "budget in function evaluations") -> None:
    p.add_argument("--evals", type=positive_int, default=None, help=help)


def add_param(p: argparse.ArgumentParser, example: str = "pop_size=20") -> None:
    """``--param/-p KEY=VALUE``, repeatable."""
    p.add_argument("--param", "-p", type=param, action="append", default=[], metavar="KEY=VALUE",
                   help=f"algorithm parameter (VALUE parsed as JSON when it can be), repeatable; e.g. -p {example}")


def add_out(p: argparse.ArgumentParser, default: str | None, help: str, *, required: bool = False,
            folder: bool = True) -> None:
    """``--out/-o``; a folder is checked while parsing (not a file, not under a file)."""
    p.add_argument("--out", "-o", default=default, required=required, type=output_dir if folder else None,
                   help=help)


def add_json(p: argparse.ArgumentParser, help: str = "print the result as JSON on standard output") -> None:
    p.add_argument("--json", action="store_true", help=help)


def add_quiet(p: argparse.ArgumentParser, help: str = "print nothing but errors (and --json)") -> None:
    p.add_argument("--quiet", "-q", action="store_true", help=help)
