"""Statistics of experiments (SPEC §7.3, §8).

Per-cell summaries, Friedman average ranks (ties share the average rank) and
Friedman's test with its post-hoc tests (Nemenyi's critical difference for all
pairs, Holm-corrected z-tests against a control), the Wilcoxon signed-rank test of
a control algorithm against each rival with Holm's step-down correction, and
Kudela's centre-bias indicator.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError

__all__ = [
    "MARK_BETTER", "MARK_SAME", "MARK_WORSE", "ERROR_FLOOR", "summarize", "friedman_ranks",
    "final_ranks", "holm", "WilcoxonResult", "wilcoxon_holm", "bias_ratios", "bias_indicator",
    "BIAS_FUNCTIONS", "FriedmanResult", "friedman_test", "nemenyi_cd", "nemenyi_pvalues", "control_holm",
    "cd_groups",
]

#: control significantly better / no significant difference / significantly worse
MARK_BETTER, MARK_SAME, MARK_WORSE = "+", "=", "\u2212"
#: errors are floored here before ratios (SPEC §7.2–7.3)
ERROR_FLOOR = 1e-8
#: functions of Kudela's indicator (SPEC §7.3)
BIAS_FUNCTIONS: tuple[str, ...] = ("F1", "F5", "F6", "F8", "F9", "F10", "F11", "F12", "F13")


def summarize(values: ArrayLike) -> dict[str, float]:
    """Mean, sample standard deviation (``ddof=1``, as MATLAB's ``std``), median, best, worst.

    Examples
    --------
    >>> s = summarize([1.0, 2.0, 4.0])
    >>> s["mean"], s["median"], s["best"], s["worst"], round(s["std"], 4)
    (2.3333333333333335, 2.0, 1.0, 4.0, 1.5275)
    """
    v = np.asarray(values, dtype=float).ravel()
    if v.size == 0:
        nan = float("nan")
        return {"mean": nan, "std": nan, "median": nan, "best": nan, "worst": nan, "n": 0}
    with np.errstate(invalid="ignore", over="ignore"):
        std = float(np.std(v, ddof=1)) if v.size > 1 else 0.0
        return {"mean": float(np.mean(v)), "std": std, "median": float(np.median(v)),
                "best": float(np.min(v)), "worst": float(np.max(v)), "n": int(v.size)}


def _rankdata(row: NDArray[np.float64]) -> NDArray[np.float64]:
    from scipy.stats import rankdata

    r = np.where(np.isnan(row), np.inf, row)  # a missing value ranks last
    return np.asarray(rankdata(r, method="average"), dtype=float)


def friedman_ranks(scores: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Friedman ranks: rank algorithms within each function, then average over functions.

    Parameters
    ----------
    scores
        Array of shape ``(n_functions, n_algorithms)``; lower is better. Ties get
        the average of the ranks they span (``1, 2.5, 2.5, 4``).

    Returns
    -------
    ranks : ndarray, shape ``(n_functions, n_algorithms)``
    mean_ranks : ndarray, shape ``(n_algorithms,)``

    References
    ----------
    .. [1] M. Friedman, "The use of ranks to avoid the assumption of normality implicit
       in the analysis of variance", J. Am. Stat. Assoc. 32 (1937) 675–701.

    Examples
    --------
    >>> ranks, mean = friedman_ranks([[1.0, 2.0, 2.0], [3.0, 1.0, 2.0]])
    >>> ranks.tolist(), mean.tolist()
    ([[1.0, 2.5, 2.5], [3.0, 1.0, 2.0]], [2.0, 1.75, 2.25])
    """
    S = np.atleast_2d(np.asarray(scores, dtype=float))
    if S.ndim != 2 or S.size == 0:
        raise ParameterError(f"scores must be a non-empty (functions, algorithms) table, got shape {S.shape}")
    ranks = np.vstack([_rankdata(row) for row in S])
    return ranks, ranks.mean(axis=0)


def final_ranks(mean_ranks: ArrayLike) -> NDArray[np.float64]:
    """Overall rank of each algorithm from its mean rank (ties averaged)."""
    return _rankdata(np.asarray(mean_ranks, dtype=float))


def holm(pvalues: ArrayLike) -> NDArray[np.float64]:
    """Holm's step-down adjusted p-values.

    With the ``m`` p-values sorted, ``p_(1) <= ... <= p_(m)``, the adjusted value is
    ``max_{j <= i} min(1, (m - j + 1) p_(j))``, returned in the input order.

    References
    ----------
    .. [1] S. Holm, "A simple sequentially rejective multiple test procedure",
       Scand. J. Statist. 6 (1979) 65–70.

    Examples
    --------
    >>> holm([0.01, 0.04, 0.03]).round(4).tolist()
    [0.03, 0.06, 0.06]
    """
    p = np.asarray(pvalues, dtype=float).ravel()
    m = p.size
    if m == 0:
        return p
    order = np.argsort(p, kind="stable")
    adj_sorted = np.minimum(1.0, np.maximum.accumulate((m - np.arange(m)) * p[order]))
    out = np.empty(m)
    out[order] = adj_sorted
    return out


@dataclass(frozen=True)
class WilcoxonResult:
    """Control vs one rival on one cell."""

    rival: str
    n: int
    statistic: float
    p: float
    p_holm: float
    median_diff: float  # median of (control - rival); negative = control better (minimisation)
    mark: str


def _wilcoxon_p(d: NDArray[np.float64]) -> tuple[float, float]:
    from scipy.stats import wilcoxon

    nz = d[d != 0]
    if nz.size == 0:
        return 0.0, 1.0  # identical runs: no evidence of a difference
    res = wilcoxon(d, zero_method="wilcox", alternative="two-sided")
    return float(res.statistic), float(res.pvalue)


def wilcoxon_holm(
    control: Mapping[str, float],
    rivals: Mapping[str, Mapping[str, float]],
    *,
    alpha: float = 0.05,
) -> list[WilcoxonResult]:
    """Wilcoxon signed-rank tests of a control against each rival, Holm-corrected.

    Parameters
    ----------
    control
        Values of the control algorithm's runs keyed by their pairing key (the
        run's seed keys: the same key means the same stream and instance).
    rivals
        For each rival name, its values keyed the same way. Only keys present in
        both are paired.
    alpha
        Significance level after Holm's correction over the rivals.

    Returns
    -------
    list of WilcoxonResult
        Marks: ``+`` the control is significantly better (lower), ``−`` worse,
        ``=`` no significant difference (or fewer than 2 pairs).

    References
    ----------
    .. [1] J. Derrac et al., "A practical tutorial on the use of nonparametric
       statistical tests...", Swarm Evol. Comput. 1 (2011) 3–18.
    """
    if not 0.0 < alpha < 1.0:
        raise ParameterError(f"alpha must be in (0, 1), got {alpha}")
    names = list(rivals)
    stats: list[tuple[int, float, float, float]] = []
    for name in names:
        keys = sorted(set(control) & set(rivals[name]))
        d = np.array([control[k] - rivals[name][k] for k in keys], dtype=float)
        d = d[np.isfinite(d)]
        if d.size < 2:
            stats.append((int(d.size), float("nan"), 1.0, float(np.median(d)) if d.size else 0.0))
            continue
        stat, p = _wilcoxon_p(d)
        stats.append((int(d.size), stat, p, float(np.median(d))))
    adj = holm([s[2] for s in stats])
    out = []
    for name, (n, stat, p, med), pa in zip(names, stats, adj, strict=True):
        mark = MARK_SAME
        if pa < alpha:
            keys = sorted(set(control) & set(rivals[name]))
            d = np.array([control[k] - rivals[name][k] for k in keys], dtype=float)
            direction = med if med != 0 else float(np.mean(d[np.isfinite(d)]))
            mark = MARK_BETTER if direction < 0 else MARK_WORSE if direction > 0 else MARK_SAME
        out.append(WilcoxonResult(name, n, stat, p, float(pa), med, mark))
    return out


def bias_ratios(
    plain: Mapping[str, Sequence[float]], shifted: Mapping[str, Sequence[float]],
    functions: Sequence[str] = BIAS_FUNCTIONS,
) -> dict[str, float]:
    """Per function, mean error on the transformed function / mean error on the plain one.

    Errors are floored at :data:`ERROR_FLOOR` (1e-8) run by run before averaging,
    so two solved functions give a ratio of 1. Functions missing from either side
    are left out.
    """
    out = {}
    for fn in functions:
        if fn not in plain or fn not in shifted or len(plain[fn]) == 0 or len(shifted[fn]) == 0:
            continue
        a = np.maximum(np.asarray(plain[fn], dtype=float), ERROR_FLOOR)
        b = np.maximum(np.asarray(shifted[fn], dtype=float), ERROR_FLOOR)
        out[fn] = float(np.mean(b) / np.mean(a))
    return out


def bias_indicator(ratios: Mapping[str, float]) -> float:
    """Kudela's centre-bias indicator: the geometric mean of :func:`bias_ratios`.

    Above 10 means the algorithm does much better when the optimum is at the centre /
    on the diagonal, i.e. it is centre-biased.

    References
    ----------
    .. [1] J. Kudela, "A critical problem in benchmarking and analysis of
       evolutionary computation methods", Nat. Mach. Intell. 4 (2022) 1238–1245.

    Examples
    --------
    >>> round(bias_indicator({"F1": 100.0, "F5": 1.0}), 6)
    10.0
    """
    v = np.asarray(list(ratios.values()), dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if v.size == 0:
        return float("nan")
    return float(np.exp(np.mean(np.log(v))))


# ------------------------------------------------------------ Friedman and post-hoc
@dataclass(frozen=True)
class FriedmanResult:
    """Friedman's test over ``n`` problems (blocks) and ``k`` algorithms."""

    statistic: float  # chi-squared statistic (ties corrected, as scipy computes it)
    p: float
    n: int
    k: int
    mean_ranks: tuple[float, ...]


def friedman_test(scores: ArrayLike) -> FriedmanResult:
    """Friedman's rank test of ``k >= 3`` algorithms on ``n >= 2`` problems (lower is better).

    Parameters
    ----------
    scores
        Array of shape ``(n_problems, n_algorithms)``; NaN ranks last within its row.

    Returns
    -------
    FriedmanResult
        ``statistic`` is ``scipy.stats.friedmanchisquare``'s chi-squared (with its tie
        correction) computed from the same within-row ranks as :func:`friedman_ranks`.

    Raises
    ------
    ParameterError
        With fewer than 3 algorithms or 2 problems.

    References
    ----------
    .. [1] J. Demšar, "Statistical comparisons of classifiers over multiple data sets",
       J. Mach. Learn. Res. 7 (2006) 1–30.

    Examples
    --------
    >>> r = friedman_test([[1, 2, 3], [1, 2, 3], [1, 3, 2], [1, 2, 3]])
    >>> round(r.statistic, 4), round(r.p, 4), r.mean_ranks
    (6.5, 0.0388, (1.0, 2.25, 2.75))
    """
    from scipy.stats import friedmanchisquare

    ranks, mean = friedman_ranks(scores)
    n, k = ranks.shape
    if k < 3 or n < 2:
        raise ParameterError(f"Friedman's test needs >= 3 algorithms on >= 2 problems, got {k} on {n}")
    if np.all(ranks == ranks[:, :1]):  # every row a full tie: no evidence of any difference
        return FriedmanResult(0.0, 1.0, n, k, tuple(float(v) for v in mean))
    res = friedmanchisquare(*ranks.T)
    return FriedmanResult(float(res.statistic), float(res.pvalue), n, k, tuple(float(v) for v in mean))


def nemenyi_cd(k: int, n: int, alpha: float = 0.05) -> float:
    """Nemenyi's critical difference of mean ranks: ``q_α √(k(k+1) / (6n))``.

    ``q_α`` is the studentized range quantile (infinite degrees of freedom) over √2,
    Demšar's Table 5 (``q_0.05`` = 1.960, 2.343, 2.569, 2.728 for k = 2 ... 5).

    Examples
    --------
    >>> round(nemenyi_cd(4, 14), 3)  # Demšar's example: 4 classifiers on 14 data sets
    1.254
    """
    from scipy.stats import studentized_range

    if not 0.0 < alpha < 1.0:
        raise ParameterError(f"alpha must be in (0, 1), got {alpha}")
    if k < 2 or n < 1:
        raise ParameterError(f"the critical difference needs k >= 2 algorithms and n >= 1 problems, got {k}, {n}")
    q = float(studentized_range.ppf(1.0 - alpha, k, np.inf)) / np.sqrt(2.0)
    return float(q * np.sqrt(k * (k + 1) / (6.0 * n)))


def nemenyi_pvalues(mean_ranks: ArrayLike, n: int) -> NDArray[np.float64]:
    """All-pairs Nemenyi p-values, shape ``(k, k)`` (1 on the diagonal).

    ``p_ij = P(Q > |R_i − R_j| √2 / √(k(k+1) / (6n)))`` with ``Q`` the studentized
    range of ``k`` means (infinite degrees of freedom): ``p_ij < α`` exactly when
    ``|R_i − R_j| >`` :func:`nemenyi_cd`.
    """
    from scipy.stats import studentized_range

    r = np.asarray(mean_ranks, dtype=float).ravel()
    k = r.size
    se = np.sqrt(k * (k + 1) / (6.0 * n))
    q = np.abs(r[:, None] - r[None, :]) * np.sqrt(2.0) / se
    p = np.asarray(studentized_range.sf(q, k, np.inf), dtype=float)
    p[np.eye(k, dtype=bool)] = 1.0
    return np.clip(p, 0.0, 1.0)


def control_holm(mean_ranks: ArrayLike, n: int, control: int = 0) -> list[tuple[int, float, float]]:
    """Friedman post-hoc against a control: ``(rival index, p, Holm-adjusted p)`` per rival.

    ``z = (R_i − R_c) / √(k(k+1) / (6n))``, two-sided normal p-values, Holm's
    step-down correction over the ``k − 1`` rivals (Demšar 2006, §3.2.2).
    """
    from scipy.stats import norm

    r = np.asarray(mean_ranks, dtype=float).ravel()
    k = r.size
    se = np.sqrt(k * (k + 1) / (6.0 * n))
    rivals = [i for i in range(k) if i != control]
    p = np.array([2.0 * float(norm.sf(abs(r[i] - r[control]) / se)) for i in rivals])
    adj = holm(p)
    return [(i, float(pi), float(ai)) for i, pi, ai in zip(rivals, p, adj, strict=True)]


def cd_groups(mean_ranks: Mapping[str, float], cd: float) -> list[tuple[str, ...]]:
    """Groups of algorithms not significantly different under Nemenyi (the diagram's bars).

    Sorted by mean rank, each maximal run of algorithms whose mean ranks span less
    than ``cd``; runs of one algorithm and runs inside another are left out.

    Examples
    --------
    >>> cd_groups({"a": 1.0, "b": 1.5, "c": 2.2, "d": 3.9}, 1.1)
    [('a', 'b'), ('b', 'c')]
    """
    items = sorted(mean_ranks.items(), key=lambda kv: (kv[1], kv[0]))
    out: list[tuple[str, ...]] = []
    last_end = -1
    for i in range(len(items)):
        j = i
        while j + 1 < len(items) and items[j + 1][1] - items[i][1] < cd:
            j += 1
        if j > i and j > last_end:
            out.append(tuple(name for name, _ in items[i:j + 1]))
            last_end = j
    return out
