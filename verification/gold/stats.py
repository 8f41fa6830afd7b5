"""Statistics of realisations for the gold records (no numpy, no scipy): Student's t
distribution and quantiles, the mean and spread of an ensemble, Welch's test, and the
prediction interval of one new realisation.

t distribution: F(t; v) = 1 - I(v / (v + t^2); v/2, 1/2) / 2 for t >= 0, I the regularized
incomplete beta function, evaluated by its continued fraction (modified Lentz; Numerical
Recipes 3rd ed., Sec. 6.4). Quantiles by bisection. test_stats.py checks them against the
t tables.
"""
import functools
import math


def _betacf(a, b, x):
    tiny, eps = 1e-300, 3e-16
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 10000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < eps:
            break
    return h


def betainc(a, b, x):
    """The regularized incomplete beta function I_x(a, b), 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    lbt = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(lbt) * _betacf(a, b, x) / a
    return 1.0 - math.exp(lbt) * _betacf(b, a, 1.0 - x) / b


def t_cdf(t, dof):
    """P(T <= t) for Student's t with dof degrees of freedom (dof > 0, real)."""
    tail = 0.5 * betainc(0.5 * dof, 0.5, dof / (dof + t * t))
    return 1.0 - tail if t >= 0 else tail


@functools.lru_cache(maxsize=4096)
def t_quantile(p, dof):
    """The p-quantile of Student's t (0 < p < 1, dof > 0)."""
    if not 0.0 < p < 1.0 or not dof > 0:
        raise ValueError(f"t_quantile: needs 0 < p < 1 and dof > 0 (p {p}, dof {dof})")
    if p < 0.5:
        return -t_quantile(1.0 - p, dof)
    lo, hi = 0.0, 1.0
    while t_cdf(hi, dof) < p:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, dof) < p:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-12 * max(1.0, hi):
            break
    return 0.5 * (lo + hi)


def mean_sd(xs):
    """(mean, sample standard deviation with divisor n - 1; 0 for one value)."""
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, sd


def welch(a, b):
    """(t, dof) of mean(b) - mean(a); None where both ensembles have no scatter."""
    (ma, sa), (mb, sb) = mean_sd(a), mean_sd(b)
    va, vb = sa * sa / len(a), sb * sb / len(b)
    if va + vb == 0:
        return None
    den = (va * va / (len(a) - 1) if va else 0.0) + (vb * vb / (len(b) - 1) if vb else 0.0)
    return (mb - ma) / math.sqrt(va + vb), (va + vb) ** 2 / den


def prediction_half_width(sd, n, alpha):
    """Half-width of the two-sided 1 - alpha prediction interval of one new draw from a normal
    population sampled n times (n >= 2) with sample deviation sd: t_{1-alpha/2, n-1} sd
    sqrt(1 + 1/n)."""
    return t_quantile(1.0 - 0.5 * alpha, n - 1) * sd * math.sqrt(1.0 + 1.0 / n)


def mean_test_half_width(sd_gold, n_gold, sd_new, n_new, alpha):
    """Half-width beyond which the means of two ensembles differ at two-sided level alpha
    (Welch's test, its degrees of freedom from the two spreads)."""
    va, vb = sd_gold * sd_gold / n_gold, sd_new * sd_new / n_new
    if va + vb == 0:
        return 0.0
    den = (va * va / (n_gold - 1) if va else 0.0) + (vb * vb / (n_new - 1) if vb and n_new > 1 else 0.0)
    dof = (va + vb) ** 2 / den if den > 0 else n_gold - 1
    return t_quantile(1.0 - 0.5 * alpha, dof) * math.sqrt(va + vb)
