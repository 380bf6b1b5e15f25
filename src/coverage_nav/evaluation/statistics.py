"""Statistics of repeated missions (ROS-free): one mission is one sample.

``summarize`` gives a figure's mean, sample standard deviation and the 95 % confidence
interval of its mean from Student's t distribution (n - 1 degrees of freedom): with the
few runs a mission grid affords (3-10) the normal approximation would claim intervals
too narrow. ``compare`` is the A/B test between two sets of runs: Welch's t-test (unequal
variances, Welch-Satterthwaite degrees of freedom) and the 95 % interval of the
difference of the means; a change is called a difference only when that interval
excludes zero.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

CONFIDENCE = 0.95


@dataclass
class Summary:
    n: int
    mean: float | None
    sd: float | None              # sample standard deviation (ddof 1); None below 2 runs
    ci95: tuple | None            # (low, high) of the mean; None below 2 runs

    @property
    def half_width(self) -> float | None:
        return None if self.ci95 is None else 0.5 * (self.ci95[1] - self.ci95[0])

    def as_dict(self) -> dict:
        return {"n": self.n, "mean": self.mean, "sd": self.sd,
                "ci95": None if self.ci95 is None else list(self.ci95)}


def finite(values) -> np.ndarray:
    """The finite numbers among ``values`` (a mission without a figure gives None)."""
    out = [float(v) for v in values if v is not None and not isinstance(v, bool) and math.isfinite(float(v))]
    return np.asarray(out, float)


def summarize(values) -> Summary:
    x = finite(values)
    n = len(x)
    if n == 0:
        return Summary(0, None, None, None)
    mean = float(x.mean())
    if n < 2:
        return Summary(1, mean, None, None)
    sd = float(x.std(ddof=1))
    half = float(stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1)) * sd / math.sqrt(n)
    return Summary(n, mean, sd, (mean - half, mean + half))


@dataclass
class Comparison:
    n_a: int
    n_b: int
    difference: float | None      # mean(b) - mean(a)
    ci95: tuple | None            # of the difference (Welch)
    p_value: float | None         # two-sided Welch t-test

    @property
    def differs(self) -> bool:
        """The 95 % interval of the difference excludes zero."""
        return self.ci95 is not None and (self.ci95[0] > 0.0 or self.ci95[1] < 0.0)

    def verdict(self) -> str:
        if self.ci95 is None:
            return "too few runs"
        return ("higher" if self.difference > 0 else "lower") if self.differs else "within the spread"

    def as_dict(self) -> dict:
        return {"n_a": self.n_a, "n_b": self.n_b, "difference": self.difference,
                "ci95": None if self.ci95 is None else list(self.ci95), "p_value": self.p_value,
                "verdict": self.verdict()}


def compare(a, b) -> Comparison:
    """B against A (``b - a``): Welch's t-test and the interval of the difference."""
    xa, xb = finite(a), finite(b)
    na, nb = len(xa), len(xb)
    if na < 2 or nb < 2:
        diff = float(xb.mean() - xa.mean()) if na and nb else None
        return Comparison(na, nb, diff, None, None)
    diff = float(xb.mean() - xa.mean())
    va, vb = xa.var(ddof=1) / na, xb.var(ddof=1) / nb
    se = math.sqrt(va + vb)
    if se == 0.0:                                 # identical constant samples
        return Comparison(na, nb, diff, (diff, diff), 1.0 if diff == 0.0 else 0.0)
    dof = (va + vb) ** 2 / (va ** 2 / (na - 1) + vb ** 2 / (nb - 1))
    t_crit = float(stats.t.ppf(0.5 + CONFIDENCE / 2, dof))
    p = float(2.0 * stats.t.sf(abs(diff) / se, dof))
    return Comparison(na, nb, diff, (diff - t_crit * se, diff + t_crit * se), p)
