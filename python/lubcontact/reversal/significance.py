"""Which of many differences from a reference are more than chance: a two-sided
Welch t-test of each pair of measure.Estimates, and Holm's step-down procedure
over the family of all of them, so that the chance of flagging any difference
that is not there is at most FAMILY_RATE over the whole family.

The fidelity study's tables (fidelity.py) bold the cells this rejects.
"""

import numpy as np
from scipy import stats

# the family-wise error rate Holm's procedure holds
FAMILY_RATE = 0.05
# the chance that a normal variable lies more than 2 standard deviations from its mean
# (about 0.0455): the false-flag rate of a two-standard-error rule, for a reference
TWO_SIGMA_RATE = float(2 * stats.norm.sf(2.0))
# two means with zero standard errors are the same when within this relative difference
# (the 3 significant digits the fidelity tables print)
SAME = 1e-3


def welch(a, b, same=SAME):
    """Two-sided p-value of Welch's t-test of a's mean against b's, from their
    Estimates (mean, standard error, n; strains in decades, as they are): t = (mean_a -
    mean_b) / sqrt(se_a^2 + se_b^2), with the Welch-Satterthwaite degrees of freedom.

    None when there is no test: fewer than 2 realisations on either side, or a mean or
    standard error that is not finite.  When both standard errors are zero: 1 for the
    same means (within a relative difference `same`; strains as values, not decades),
    0 for different ones (a deterministic difference)."""
    if a is None or b is None or a.n < 2 or b.n < 2:
        return None
    if not np.all(np.isfinite([a.mean, b.mean, a.se, b.se])):
        return None
    va, vb = a.se ** 2, b.se ** 2
    if va + vb == 0:
        if a.log:
            close = abs(10 ** (a.mean - b.mean) - 1) <= same
        else:
            close = abs(a.mean - b.mean) <= same * max(abs(a.mean), abs(b.mean))
        return 1.0 if close else 0.0
    t = (a.mean - b.mean) / np.sqrt(va + vb)
    dof = (va + vb) ** 2 / (va ** 2 / (a.n - 1) + vb ** 2 / (b.n - 1))
    return float(2 * stats.t.sf(abs(t), dof))


def holm(p, rate=FAMILY_RATE):
    """Holm's step-down procedure: whether each p-value's hypothesis is rejected at a
    family-wise error rate `rate`.  The k-th smallest (k from 0) of the M p-values is
    rejected while it is <= rate / (M - k); the first that is not stops it, and it and
    all larger ones are kept (tied p-values are either all rejected or all kept)."""
    p = np.asarray(p, dtype=float)
    rejected = np.zeros(len(p), dtype=bool)
    for k, i in enumerate(np.argsort(p, kind="stable")):
        if not p[i] <= rate / (len(p) - k):
            break
        rejected[i] = True
    return [bool(r) for r in rejected]
