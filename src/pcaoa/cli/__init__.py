"""The ``pcaoa`` command line: argument parsing and printing only.

Each sub-command lives in its own module ``pcaoa.cli.<name>`` with two functions,
``add_parser(subparsers)`` and ``run(args) -> int``. Errors a user can cause
(:class:`~pcaoa.errors.PcaoaError`, bad files) print one line and exit with code 2.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence

from ..errors import PcaoaError

__all__ = ["main", "build_parser", "CliError"]

#: sub-command modules, in the order ``pcaoa --help`` lists them (``listing`` holds
#: ``pcaoa list``: a module named ``list`` would shadow the builtin in this package)
COMMANDS = ("plan", "optimize", "listing", "scenario", "reference", "bench", "reproduce", "export", "view", "report")


class CliError(PcaoaError):
    """A command-line usage error (printed as one line, exit code 2)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit code 2, no traceback
        self.exit(2, f"pcaoa: error: {message}\n")


def _modules(only: Sequence[str] | None = None) -> list[object]:
    # every command module ships with the package: a failing import is a bug, never skipped
    return [importlib.import_module(f"{__name__}.{name}") for name in (COMMANDS if only is None else only)]


def _command_of(argv: Sequence[str]) -> str | None:
    """The sub-command module ``argv`` runs, when its first word names one (else ``None``: build them all)."""
    first = next((a for a in argv if not a.startswith("-")), None)
    if first is None or first != (argv[0] if argv else None):  # an option before the command: parse it all
        return None
    name = "listing" if first == "list" else first
    return name if name in COMMANDS else None


def build_parser(only: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser of every sub-command, or of ``only`` those (``pcaoa plan ...`` imports only ``plan``)."""
    from .. import __version__

    parser = _Parser(
        prog="pcaoa",
        description="Terrain-aware UAV path planning with compact metaheuristics "
        "(AOA, CAOA, PCAOA and their peers).",
    )
    parser.add_argument("--version", action="version", version=f"pcaoa {__version__}")
    parser.add_argument("--import", dest="imports", action="append", default=[], metavar="MODULE",
                        help="import a module (or .py file) that registers optimizers before the command; "
                        "repeatable; bench worker processes import it too")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for mod in _modules(only):
        mod.add_parser(sub)  # type: ignore[attr-defined]
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``pcaoa`` console script."""
    words = _glue_negative_values(list(argv) if argv is not None else sys.argv[1:])
    command = _command_of(words)
    parser = build_parser(None if command is None else [command])
    args = parser.parse_args(words)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        if args.imports:
            from ..registry import import_plugins

            import_plugins(args.imports)
        return int(args.run(args) or 0)
    except PcaoaError as exc:
        print(f"pcaoa: error: {_one_line(str(exc))}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (`pcaoa list | head`): nothing to report
        sys.stderr.close()
        return 0
    except OSError as exc:  # a path the user gave: missing, a directory, read-only, under a file, disk full
        where = f": {exc.filename}" if exc.filename else ""
        print(f"pcaoa: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pcaoa: interrupted", file=sys.stderr)
        return 130


#: options whose value is a comma-separated list of numbers that may start with a minus sign
_NUMBER_LIST_OPTIONS = ("--origin",)
_NUMBER_LIST = re.compile(r"^-\d[\d.eE+-]*(,\s*-?[\d.eE+-]+)+$")


def _glue_negative_values(words: list[str]) -> list[str]:
    """``--origin -33.9,151.2,50`` as ``--origin=-33.9,151.2,50``: argparse takes a leading minus for an option."""
    out: list[str] = []
    i = 0
    while i < len(words):
        w = words[i]
        if w in _NUMBER_LIST_OPTIONS and i + 1 < len(words) and _NUMBER_LIST.match(words[i + 1]):
            out.append(f"{w}={words[i + 1]}")
            i += 2
            continue
        out.append(w)
        i += 1
    return out


def _one_line(text: str) -> str:
    return " ".join(text.split()) if "\n" in text else text


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
