"""Statistics against hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pcaoa.errors import ParameterError
from pcaoa.experiments.stats import (
    MARK_BETTER,
    MARK_SAME,
    MARK_WORSE,
    bias_indicator,
    bias_ratios,
    final_ranks,
    friedman_ranks,
    holm,
    summarize,
    wilcoxon_holm,
)


def test_summarize_by_hand():
    s = summarize([3.0, 1.0, 2.0, 6.0])
    assert s["mean"] == 3.0 and s["median"] == 2.5 and s["best"] == 1.0 and s["worst"] == 6.0
    assert s["std"] == pytest.approx(np.sqrt((0 + 4 + 1 + 9) / 3))  # sample std, ddof=1
    assert summarize([5.0])["std"] == 0.0
    assert summarize([])["n"] == 0


def test_friedman_ranks_with_ties_by_hand():
    # function 1: B and C tie for ranks 2 and 3 -> 2.5 each
    # function 2: all three tie -> 2 each
    # function 3: C < A < B
    scores = [[1.0, 5.0, 5.0], [7.0, 7.0, 7.0], [2.0, 3.0, 1.0]]
    ranks, mean = friedman_ranks(scores)
    assert ranks.tolist() == [[1.0, 2.5, 2.5], [2.0, 2.0, 2.0], [2.0, 3.0, 1.0]]
    assert mean == pytest.approx([5 / 3, 7.5 / 3, 5.5 / 3])
    assert final_ranks(mean).tolist() == [1.0, 3.0, 2.0]
    assert final_ranks([1.5, 1.5, 3.0]).tolist() == [1.5, 1.5, 3.0]


def test_friedman_missing_value_ranks_last():
    ranks, _ = friedman_ranks([[np.nan, 1.0, 2.0]])
    assert ranks.tolist() == [[3.0, 1.0, 2.0]]
    with pytest.raises(ParameterError):
        friedman_ranks(np.zeros((0, 3)))


def test_holm_by_hand():
    # sorted p: 0.01 (x4 = 0.04), 0.02 (x3 = 0.06), 0.03 (x2 = 0.06), 0.5 (x1 = 0.5)
    adj = holm([0.03, 0.5, 0.01, 0.02])
    assert adj == pytest.approx([0.06, 0.5, 0.04, 0.06])
    # monotonicity is enforced: a later, smaller product is raised to the running max
    assert holm([0.01, 0.011]) == pytest.approx([0.02, 0.02])
    assert holm([0.4, 0.9]) == pytest.approx([0.8, 0.9])
    assert holm([0.6, 0.7]).max() == 1.0  # capped at 1
    assert holm([]).size == 0


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=1, max_size=12))
def test_holm_properties(ps):
    p = np.asarray(ps)
    adj = holm(p)
    assert np.all(adj >= p - 1e-15) and np.all(adj <= 1.0)
    order = np.argsort(p, kind="stable")
    assert np.all(np.diff(adj[order]) >= -1e-15)  # order preserved


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 6), st.integers(1, 8), st.randoms(use_true_random=False))
def test_friedman_rank_sums(k, n, rnd):
    scores = np.array([[rnd.choice([0.0, 1.0, 2.0, rnd.random()]) for _ in range(k)] for _ in range(n)])
    ranks, mean = friedman_ranks(scores)
    assert ranks.sum(axis=1) == pytest.approx(np.full(n, k * (k + 1) / 2))
    assert mean.sum() == pytest.approx(k * (k + 1) / 2)


def test_wilcoxon_marks():
    rng = np.random.default_rng(0)
    keys = [f"k{i}" for i in range(20)]
    base = rng.random(20)
    control = dict(zip(keys, base, strict=True))
    worse = dict(zip(keys, base + 1.0 + rng.random(20), strict=True))
    better = dict(zip(keys, base - 1.0 - rng.random(20), strict=True))
    same = dict(control)
    noisy = dict(zip(keys, base + rng.normal(0, 1e-3, 20), strict=True))
    res = {w.rival: w for w in wilcoxon_holm(control, {"w": worse, "b": better, "s": same, "n": noisy})}
    assert res["w"].mark == MARK_BETTER  # the control is better than a worse rival
    assert res["b"].mark == MARK_WORSE
    assert res["s"].mark == MARK_SAME and res["s"].p == 1.0
    assert res["n"].n == 20
    # Holm: p_holm is at least the raw p
    assert all(w.p_holm >= w.p for w in res.values())


def test_wilcoxon_pairs_by_key_only():
    control = {"a": 1.0, "b": 2.0, "c": 3.0}
    rival = {"b": 5.0, "c": 6.0, "z": -100.0}
    (w,) = wilcoxon_holm(control, {"r": rival})
    assert w.n == 2
    (w,) = wilcoxon_holm({"a": 1.0}, {"r": {"a": 2.0}})
    assert w.mark == MARK_SAME  # one pair cannot be tested
    with pytest.raises(ParameterError):
        wilcoxon_holm(control, {"r": rival}, alpha=1.5)


def test_bias_indicator_by_hand():
    plain = {"F1": [0.0, 0.0], "F5": [10.0, 30.0], "F9": [1e-3]}
    moved = {"F1": [1e-2, 3e-2], "F5": [20.0, 20.0], "F9": [1e-3]}
    r = bias_ratios(plain, moved, ("F1", "F5", "F9", "F13"))
    # F1: errors floored at 1e-8 -> mean 1e-8; moved mean 2e-2 -> 2e6
    assert r == pytest.approx({"F1": 2e6, "F5": 1.0, "F9": 1.0})
    assert bias_indicator(r) == pytest.approx((2e6) ** (1 / 3))
    assert np.isnan(bias_indicator({}))


# ------------------------------------------------------------ Friedman and post-hoc
def test_friedman_test_by_hand_and_against_scipy():
    from scipy.stats import friedmanchisquare

    from pcaoa.experiments.stats import friedman_test

    # n = 4 problems, k = 3: ranks sum to 4, 9, 11; chi2 = 12/(n k (k+1)) Σ R_j² − 3 n (k+1) = 6.5
    S = np.array([[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [1.0, 3.0, 2.0], [1.0, 2.0, 3.0]])
    r = friedman_test(S)
    assert r.statistic == pytest.approx(12 / (4 * 3 * 4) * (4**2 + 9**2 + 11**2) - 3 * 4 * 4)
    assert r.p == pytest.approx(np.exp(-6.5 / 2))  # chi-squared with 2 df: p = exp(-x/2)
    rng = np.random.default_rng(3)
    X = rng.normal(size=(12, 5))
    assert friedman_test(X).p == pytest.approx(friedmanchisquare(*X.T).pvalue)
    assert friedman_test(np.ones((4, 3))).p == 1.0
    with pytest.raises(ParameterError):
        friedman_test(S[:, :2])


def test_nemenyi_critical_difference_matches_demsar_table():
    from pcaoa.experiments.stats import nemenyi_cd

    # Demšar (2006), Table 5: q_0.05 for k = 2..6, and q_0.10 for k = 4; CD = q sqrt(k(k+1)/(6N))
    for k, q in ((2, 1.960), (3, 2.343), (4, 2.569), (5, 2.728), (6, 2.850)):
        assert nemenyi_cd(k, 6) == pytest.approx(q * np.sqrt(k * (k + 1) / 36), abs=2e-3)
    assert nemenyi_cd(4, 14, alpha=0.10) == pytest.approx(2.291 * np.sqrt(20 / 84), abs=2e-3)


def test_nemenyi_pvalues_agree_with_the_critical_difference():
    from pcaoa.experiments.stats import nemenyi_cd, nemenyi_pvalues

    cd = nemenyi_cd(4, 10)
    ranks = np.array([1.0, 1.0 + cd - 1e-6, 1.0 + cd + 1e-6, 4.0])
    p = nemenyi_pvalues(ranks, 10)
    assert p[0, 1] > 0.05 > p[0, 2] and p[0, 0] == 1.0 and np.allclose(p, p.T)
    assert p[1, 2] == pytest.approx(1.0, abs=1e-3) or p[1, 2] > 0.9


def test_control_holm_by_hand():
    from scipy.stats import norm

    from pcaoa.experiments.stats import control_holm

    se = np.sqrt(3 * 4 / (6 * 8))  # k = 3, n = 8
    out = control_holm([1.2, 2.3, 2.5], 8, control=0)
    p1, p2 = 2 * norm.sf(1.1 / se), 2 * norm.sf(1.3 / se)
    assert [o[0] for o in out] == [1, 2]
    assert out[0][1] == pytest.approx(p1) and out[1][1] == pytest.approx(p2)
    assert out[1][2] == pytest.approx(min(1, 2 * p2)) and out[0][2] == pytest.approx(max(2 * p2, p1))


def test_cd_groups_are_maximal_runs_within_cd():
    from pcaoa.experiments.stats import cd_groups

    assert cd_groups({"a": 1.0, "b": 1.5, "c": 2.2, "d": 3.9}, 1.1) == [("a", "b"), ("b", "c")]
    assert cd_groups({"a": 1.0, "b": 2.0, "c": 3.0}, 0.5) == []
    assert cd_groups({"a": 1.0, "b": 2.0, "c": 3.0}, 5.0) == [("a", "b", "c")]
