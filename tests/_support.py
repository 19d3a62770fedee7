"""Shared test helpers: small inline problems that do not depend on pcaoa.benchmarks."""

from __future__ import annotations

import numpy as np

import pcaoa


def sphere(X: np.ndarray) -> np.ndarray:
    return np.sum(X * X, axis=1)


def shifted_sphere_problem(dim: int = 10, seed: int = 12345, half_width: float = 100.0) -> pcaoa.Problem:
    """Sphere whose optimum is drawn per coordinate in the inner 80 % of the box (off the diagonal)."""
    rng = np.random.default_rng(seed)
    opt = rng.uniform(-0.8 * half_width, 0.8 * half_width, dim)

    def f(X: np.ndarray) -> np.ndarray:
        return np.sum((X - opt) ** 2, axis=1)

    return pcaoa.Problem(f, [(-half_width, half_width)] * dim, name="shifted-sphere", f_star=0.0, x_star=opt)




def run_cli(argv: list[str], capsys) -> tuple[int, str]:
    """Run ``pcaoa ARGV`` in this process: its exit code (argparse's included) and its standard error."""
    from pcaoa.cli import main

    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    return int(code or 0), capsys.readouterr().err


def assert_one_line(code: int, err: str, fragment: str, *, warnings_allowed: bool = True) -> None:
    """Exit code 2 and one line of error naming ``fragment`` (``pcaoa: warning:`` lines aside, if allowed)."""
    assert code == 2, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    if warnings_allowed:
        lines = [ln for ln in lines if not ln.startswith("pcaoa: warning:")]
    assert len(lines) == 1, err
    assert fragment in lines[0], lines[0]
