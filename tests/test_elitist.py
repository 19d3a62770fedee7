"""``variant="elitist"`` of PCAOA and CAOA (SPEC §5.5) and the ``rebuild`` option."""

from __future__ import annotations

import numpy as np
import pytest

import pcaoa
from pcaoa.errors import ParameterError
from pcaoa.experiments.runner import benchmark_problem
from pcaoa.optimizers.caoa import elitist_pair
from pcaoa.optimizers.compact import merge_pools


def test_elitist_pair_keeps_the_elite_on_ties_and_takes_strictly_better():
    win = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    lose = np.zeros((3, 2))
    elite = np.array([[9.0, 9.0], [8.0, 8.0], [7.0, 7.0]])
    f_win, elite_f = np.array([1.0, 5.0, 4.0]), np.array([2.0, 5.0, 3.0])
    w, l, fw = elitist_pair(win, lose, f_win, elite, elite_f)
    np.testing.assert_array_equal(w, [[1, 1], [8, 8], [7, 7]])  # better, tie -> elite, worse -> elite
    np.testing.assert_array_equal(l, [[9, 9], [2, 2], [3, 3]])  # the loser is the other of (w, elite)
    np.testing.assert_array_equal(fw, [1.0, 5.0, 3.0])


def test_elitist_pair_on_one_vector():
    w, l, fw = elitist_pair(np.ones(3), np.zeros(3), 4.0, np.full(3, 2.0), 1.0)
    np.testing.assert_array_equal(w, [2, 2, 2])
    np.testing.assert_array_equal(l, [1, 1, 1])
    assert fw == 1.0


def test_rebuild_best_centres_on_the_best_kept_individual():
    U = np.array([[0.5, 0.5], [-0.5, 0.1], [0.2, -0.2], [0.9, 0.9]])
    f = np.array([3.0, 1.0, 2.0, 10.0])
    m_mean, s_mean, u, fu = merge_pools(U[None], f[None], 1e-3, "mean")
    m_best, s_best, _, _ = merge_pools(U[None], f[None], 1e-3, "best")
    np.testing.assert_array_equal(u[0], U[1])
    assert fu[0] == 1.0
    np.testing.assert_array_equal(m_best[0], U[1])
    kept = U[[1, 2, 0]]  # f < mean(f) = 4, in order of f
    np.testing.assert_array_equal(m_mean[0], kept.mean(axis=0))  # the same floating-point values
    np.testing.assert_array_equal(s_mean[0], np.maximum(kept.std(axis=0), 1e-3))
    np.testing.assert_array_equal(s_mean, s_best)  # only the centre changes


@pytest.mark.parametrize("name", ["pcaoa", "caoa"])
def test_elitist_is_a_registered_variant(name):
    choices = pcaoa.get_optimizer(name).params["variant"].choices
    assert "elitist" in choices and "paper" in choices and "authors" in choices


def test_rebuild_is_refused_for_the_authors_port():
    with pytest.raises(ParameterError, match="rebuild"):
        pcaoa.minimize(lambda X: np.sum(X**2, axis=1), [(-1, 1)] * 3, algorithm="pcaoa", max_iter=5,
                       variant="authors", rebuild="best")


def test_elitist_pcaoa_beats_paper_on_shifted_sphere():
    # SPEC §5.5: the gain is on moved optima (medians of 5 seeds; measured gap is >100x).
    # CAOA's elitist variant shows no such gain: without communication its sigma stays
    # near lambda (issue 17), so only PCAOA is asserted here.
    prob = benchmark_problem("F1", 10, "shifted", 0, 0)
    med = {v: np.median([pcaoa.minimize(prob, algorithm="pcaoa", max_iter=300, rng=s, variant=v).fun
                         for s in range(5)]) for v in ("paper", "elitist")}
    assert med["elitist"] < med["paper"] / 10


def test_elitist_elite_never_gets_worse():
    prob = benchmark_problem("F9", 10, "shifted", 0, 0)
    opt = pcaoa.get_optimizer("pcaoa")(prob, max_iter=60, rng=3, variant="elitist", rebuild="best")
    last = None
    while opt.t < 60:
        X = opt.ask()
        event = opt.tell(X, prob(X))
        if event == "iteration":
            cur = float(opt.elite_f.min())
            assert last is None or cur <= last
            last = cur
