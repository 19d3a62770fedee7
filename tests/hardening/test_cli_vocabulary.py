"""Issue 11 item 5: one CLI vocabulary, the same flag meaning the same thing in every sub-command."""

from __future__ import annotations

import argparse

import pytest

from pcaoa.cli import build_parser, main

VOCABULARY = {"-s": "--scenario", "-a": "--algorithm", "-n": "--iterations", "-p": "--param", "-o": "--out",
              "-q": "--quiet"}


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(sub.choices)


def test_every_short_flag_means_the_same_everywhere():
    subs = _subparsers()
    assert {"plan", "optimize", "bench", "reproduce", "reference", "export"} <= set(subs)
    for name, p in subs.items():
        for action in p._actions:
            opts = set(action.option_strings)
            for short, long in VOCABULARY.items():
                if short in opts:
                    assert long in opts, f"pcaoa {name}: {short} is {sorted(opts)}, not {long}"
            if "--seed" in opts:
                assert opts == {"--seed"}, f"pcaoa {name}: --seed has a short form {sorted(opts)}"


@pytest.mark.parametrize("command", ["plan", "optimize", "bench"])
def test_param_and_iterations_everywhere(command):
    p = _subparsers()[command]
    flags = {o for a in p._actions for o in a.option_strings}
    assert {"--param", "-p", "--iterations", "-n", "--evals", "--seed", "--json", "--quiet"} <= flags


def test_optimize_variant_is_an_alias_of_param(capsys):
    import json

    assert main(["optimize", "-a", "aoa", "-f", "F1", "-d", "3", "-n", "5", "--variant", "authors", "--json"]) == 0
    a = json.loads(capsys.readouterr().out)
    assert main(["optimize", "-a", "aoa", "-f", "F1", "-d", "3", "-n", "5", "-p", "variant=authors", "--json"]) == 0
    b = json.loads(capsys.readouterr().out)
    assert a["params"]["variant"] == b["params"]["variant"] == "authors" and a["fun"] == b["fun"]
    assert main(["optimize", "-a", "aoa", "-n", "2", "--variant", "paper", "-p", "variant=authors"]) == 2
    assert "disagree" in capsys.readouterr().err


def test_bench_param_reaches_every_run(tmp_path, capsys):
    import json

    out = tmp_path / "b"
    assert main(["bench", "-a", "pso", "--functions", "F1", "--dims", "2", "--runs", "1", "-n", "3", "-p",
                 "pop_size=7", "--no-plots", "-o", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert any("pop_size=7" in json.dumps(c) for c in doc["cells"])
    from pcaoa.experiments.store import ResultStore

    with ResultStore(out / "runs.sqlite") as store:
        (row,) = store.rows()
    assert json.loads(row["params"])["pop_size"] == 7 and row["nfev"] == 7 * 4
