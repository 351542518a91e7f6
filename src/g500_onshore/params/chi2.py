"""Chi-square quantiles for the navigation filter's gates, in closed form (no scipy at start-up).

For 1 and 3 degrees of freedom the distribution function is elementary:

    F_1(x) = erf(sqrt(x/2)),    F_3(x) = erf(sqrt(x/2)) - sqrt(2x/pi) exp(-x/2),

(and F_2(x) = 1 - exp(-x/2)). :func:`chi2_quantile` inverts it by bisection on the upper tail
(computed with erfc, so that p = 0.99999 keeps its digits) to a relative 1e-14; the unit tests
compare it with ``scipy.stats.chi2.ppf``.
"""
from __future__ import annotations

import math

__all__ = ["chi2_cdf", "chi2_sf", "chi2_quantile", "CHI2_DOFS"]

CHI2_DOFS = (1, 2, 3)


def chi2_sf(x: float, dof: int) -> float:
    """Upper tail 1 - F(x) of the chi-square distribution with ``dof`` in (1, 2, 3)."""
    if dof not in CHI2_DOFS:
        raise ValueError(f"chi-square with {dof} degrees of freedom is not supported (only {CHI2_DOFS})")
    if x <= 0.0:
        return 1.0
    if dof == 2:
        return math.exp(-0.5 * x)
    tail = math.erfc(math.sqrt(0.5 * x))
    if dof == 3:
        tail += math.sqrt(2.0 * x / math.pi) * math.exp(-0.5 * x)
    return tail


def chi2_cdf(x: float, dof: int) -> float:
    """F(x) of the chi-square distribution with ``dof`` in (1, 2, 3)."""
    if dof not in CHI2_DOFS:
        raise ValueError(f"chi-square with {dof} degrees of freedom is not supported (only {CHI2_DOFS})")
    if x <= 0.0:
        return 0.0
    if dof == 2:
        return -math.expm1(-0.5 * x)
    f = math.erf(math.sqrt(0.5 * x))
    if dof == 3:
        f -= math.sqrt(2.0 * x / math.pi) * math.exp(-0.5 * x)
    return f


def chi2_quantile(p: float, dof: int) -> float:
    """The x with F(x) = p, 0 < p < 1 (``scipy.stats.chi2.ppf(p, dof)``)."""
    if not (0.0 < p < 1.0):
        raise ValueError(f"probability must lie in (0, 1), got {p!r}")
    if dof not in CHI2_DOFS:
        raise ValueError(f"chi-square with {dof} degrees of freedom is not supported (only {CHI2_DOFS})")
    if dof == 2:
        return -2.0 * math.log1p(-p)
    upper = p > 0.5
    q = 1.0 - p

    def below(x: float) -> bool:           # F(x) < p, decided on the more precise side
        return chi2_sf(x, dof) > q if upper else chi2_cdf(x, dof) < p

    lo, hi = 0.0, 1.0
    while below(hi):
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if below(mid):
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-14 * hi:
            break
    return 0.5 * (lo + hi)
