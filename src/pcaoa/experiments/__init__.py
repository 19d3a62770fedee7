"""Experiments: grids of runs, resumable storage, statistics and reports (SPEC §7–8, §10)."""

from .executors import run_experiment
from .runner import (
    PROTOCOLS,
    TRANSFORMS,
    AlgorithmSpec,
    Budget,
    ExperimentError,
    RunSpec,
    benchmark_problem,
    build_grid,
    execute_run,
    make_budget,
    parse_algorithms,
    seed_keys,
)
from .store import SCHEMA_VERSION, ResultStore, StoreError

__all__ = [
    "PROTOCOLS", "TRANSFORMS", "AlgorithmSpec", "Budget", "ExperimentError", "RunSpec",
    "benchmark_problem", "build_grid", "execute_run", "make_budget", "parse_algorithms",
    "run_experiment", "seed_keys", "SCHEMA_VERSION", "ResultStore", "StoreError",
]
