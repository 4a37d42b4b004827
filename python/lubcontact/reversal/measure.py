"""The numbers of one realisation of in.reversal (or of an ensemble mean), and
their statistics over realisations.

measurements() is the one measurement of a realisation: the report, its
criteria, the fidelity study, the Stokes-number convergence, the drag check and
bench/accuracy.py all take their numbers from it.  estimates() gives each
number's mean ± standard error over the realisations (analysis.standard_error;
strains in decades, as their geometric mean).  What the numbers test is in
docs/physics.rst; the criteria that judge them are criteria.CRITERIA.
"""

from typing import NamedTuple

import numpy as np

from .. import analysis, compare
from .protocol import ETA_F

# the strains after reversal over which sigma^l is averaged (its plateau)
PLATEAU = (3e-4, 1e-2)
# a sigma^l surge after reversal: the maximum over SURGE_WINDOW, above every point
# before the window by more than SURGE_ABOVE (the paper's rises by half)
SURGE_WINDOW = (2e-4, 0.1)
SURGE_ABOVE = 0.2
# the window's starts the same verdict is also given for (key s_l_surge_from_<start>);
# the verdict of record is SURGE_WINDOW's
SURGE_STARTS = ("1e-4", "2e-4", "5e-4", "1e-3")


def ratio(a, b):
    """a / b, with inf (or nan for 0/0) instead of an error when b is 0."""
    if b == 0:
        return float("nan") if a == 0 else float("inf") * np.sign(a)
    return a / b


def measurements(table, settings=None, rate=None):
    """The numbers of one realisation's table (or of an ensemble mean): steady means
    over the second half of the pre-shear, the end of the rest, and the transient after
    reversal; with the shear rate, eta_r = sigma_bar / (eta_f gdot) (sigma: the pair
    stress) and, when the table has the drag's stress s_d, eta_r_with_drag =
    (sigma_bar + sigma^d_bar) / (eta_f gdot).  settings: unused, kept for the callers
    that pass the scale's."""
    steady = lambda column: analysis.steady_mean(table, column)  # noqa: E731
    s_bar = steady("s")
    p_bar = steady("P")
    rev = analysis.reversed_phase(table)
    strain = rev["strain"]
    m = dict(s_bar=s_bar, P_bar=p_bar, contact_share=steady("s_c") / s_bar,
             Pc_share=steady("P_c") / p_bar, Zc_steady=steady("Zc"),
             Zhmin_steady=steady("Zhmin"), A_xy_steady=steady("A_xy"),
             open_close_ratio=steady("s_lo") / steady("s_lc"))
    rest = table["phase"] == analysis.PHASE_REST
    m["Zc_end_rest"] = float(table["Zc"][rest][-1])
    m["Zhmin_end_rest"] = float(table["Zhmin"][rest][-1])
    m["A_xy_end_rest"] = float(table["A_xy"][rest][-1])
    m["s_l_steady"] = steady("s_l")
    m["s_l_at_1e-4"] = analysis.value_at(strain, rev["s_l"], 1e-4)
    # from 2e-4: the paper's surge follows the resumption of the steady value at <= 1e-4
    m["s_l_peak_strain"], m["s_l_peak"], m["s_l_before_max"], m["s_l_surge"] = surge(
        strain, rev["s_l"], *SURGE_WINDOW)
    # whether that maximum is the window's first point: censored by the window's edge
    first = strain[strain >= SURGE_WINDOW[0]]
    m["s_l_peak_at_window_start"] = (float(m["s_l_peak_strain"] == first[0])
                                     if np.isfinite(m["s_l_peak"]) else float("nan"))
    for start in SURGE_STARTS:
        m["s_l_surge_from_" + start] = surge(strain, rev["s_l"], float(start),
                                             SURGE_WINDOW[1])[3]
    # the true maximum after reversal, over every strain from the first point
    m["s_l_max_strain"], m["s_l_max"] = analysis.peak(strain, rev["s_l"])
    m["Zhmin_min_strain"], m["Zhmin_min"] = analysis.minimum(strain, rev["Zhmin"], hi=0.5)
    m["P_l_min_strain"], m["P_l_min"] = analysis.minimum(strain, rev["P_l"], lo=1e-5, hi=0.1)
    m["s_min_strain"], m["s_min"] = analysis.minimum(strain, rev["s"], lo=1e-3)
    m["A_xy_sign_change_strain"] = analysis.first_crossing(strain, rev["A_xy"])
    m["s_l_at_1e-3"] = analysis.value_at(strain, rev["s_l"], 1e-3)
    m["rep_ratio"] = ratio(steady("s_r"), steady("s_c"))
    m["h_steady"] = steady("h")
    m["h_end_rest"] = float(table["h"][rest][-1])
    m["s_end_share"] = float(rev["s"][-1] / s_bar)
    m["Zc_end"] = float(rev["Zc"][-1])
    m["s_c_end_share"] = float(rev["s_c"][-1] / s_bar)
    m.update(_ratios(m, strain, rev))
    if "spin" in table:
        m["spin_steady"] = steady("spin")
        m["spin_at_1e-2"] = analysis.value_at(strain, rev["spin"], 1e-2)
    if "Zc_P" in table:
        m["Zc_P_steady"] = steady("Zc_P")
    if "s_d" in table:    # the drag's own stress (0 without the drag)
        m["s_d_steady"] = steady("s_d")
        m["s_d_share"] = steady("s_d") / s_bar
    if rate:
        m["eta_r"] = s_bar / (ETA_F * rate)
        if "s_d" in table:
            m["eta_r_with_drag"] = (s_bar + m["s_d_steady"]) / (ETA_F * rate)
    return m


def surge(strain, s_l, lo, hi):
    """(strain, value) of the maximum of s_l over [lo, hi], the maximum before lo (nan
    if no point) and whether it is a surge: a maximum a good way (SURGE_ABOVE) above
    every point before the window (the paper's rises by half), not the tail of a decay
    into it nor a plateau that began earlier."""
    peak_strain, peak = analysis.peak(strain, s_l, lo=lo, hi=hi)
    before = strain < lo
    before_max = float(np.max(s_l[before])) if before.any() else float("nan")
    return peak_strain, peak, before_max, bool(not before.any()
                                                or peak > (1 + SURGE_ABOVE) * before_max)


def _ratios(m, strain, rev):
    """The measurements the criteria compare, as shares of their steady values."""
    s_l = m["s_l_steady"]
    plateau = (strain >= PLATEAU[0]) & (strain <= PLATEAU[1])
    early = (strain >= 1e-5) & (strain < SURGE_WINDOW[0])
    s_l_plateau = float(np.mean(rev["s_l"][plateau])) if plateau.any() else float("nan")
    # the transient's sigma^l values, each over steady sigma^l (_ratio) and over the
    # steady total shear stress sigma_bar (_over_s, the normalisation of the paper's figures)
    transient = {"1e-5": analysis.value_at(strain, rev["s_l"], 1e-5),
                 # the lowest sigma^l before the surge window: a dip the surge would rise from
                 "early_min": float(np.min(rev["s_l"][early])) if early.any() else float("nan"),
                 "1e-4": m["s_l_at_1e-4"], "plateau": s_l_plateau, "peak": m["s_l_peak"],
                 "max": m["s_l_max"]}
    over_s = {f"s_l_{k}_over_s": v / m["s_bar"] for k, v in transient.items()}
    return {"s_l_ratio_1e-5": transient["1e-5"] / s_l,
            "s_l_early_min_ratio": transient["early_min"] / s_l,
            "s_l_ratio_1e-4": m["s_l_at_1e-4"] / s_l,
            "s_l_peak_ratio": m["s_l_peak"] / s_l,
            "s_l_max_ratio": m["s_l_max"] / s_l,
            "s_l_plateau": s_l_plateau,
            "s_l_plateau_ratio": s_l_plateau / s_l,
            **over_s,
            # which parts carry sigma^l over the plateau's strains
            "s_ln_plateau_share": _share(rev, "s_ln", "s_l", plateau),
            "s_lo_plateau_share": _share(rev, "s_lo", "s_l", plateau),
            "s_l_share": s_l / m["s_bar"],
            "Pl_min_share": m["P_l_min"] / m["P_bar"], "s_min_share": m["s_min"] / m["s_bar"],
            "h_rest_growth": m["h_end_rest"] / m["h_steady"]}


def _share(table, part, whole, rows):
    """sum of a part over sum of the whole over the rows (nan without rows or columns)."""
    if not rows.any() or part not in table or whole not in table:
        return float("nan")
    return float(np.sum(table[part][rows]) / np.sum(table[whole][rows]))


class Estimate(NamedTuple):
    """Mean and standard error of a measurement over n realisations (in decades, of
    log10 of the values, when log)."""
    mean: float
    se: float
    n: int
    log: bool = False


def estimate(values, log=False):
    """Estimate of per-realisation values: mean and standard error (0 for one)."""
    v = np.asarray(values, dtype=float)
    if log:
        with np.errstate(divide="ignore", invalid="ignore"):
            v = np.log10(v)
    return Estimate(float(np.mean(v)), float(analysis.standard_error(v)), len(v), log)


def estimates(tables, settings=None, rate=None):
    """{key: Estimate} of every number measurements() gives, over the realisations
    (tables); strains (keys ending in _strain) as their geometric mean, in decades."""
    per = [measurements(t, settings, rate) for t in tables]
    keys = [k for k in per[0] if all(k in p for p in per)]
    return {k: estimate([p[k] for p in per], k.endswith("_strain")) for k in keys}


def estimate_text(est):
    """'mean ± SE' of an Estimate (a strain: its geometric mean ± SE in decades)."""
    if est.log:
        return f"{10 ** est.mean:.2g} ± {est.se:.2g} dec"
    return f"{est.mean:.3g} ± {est.se:.2g}"


def with_se(value, est, fmt=".2f"):
    """A value decided on the ensemble mean, with the realisations' SE of it."""
    if est is None:
        return f"{value:{fmt}}"
    return f"{value:{fmt}} ± {est.se:.2g}" + (" dec" if est.log else "")


def curve_se(tables, strain):
    """The realisations' standard error of sigma / steady sigma after reversal at strain."""
    if len(tables) < 2:
        return 0.0
    _, data = compare.ensemble(dict(enumerate(tables)), np.asarray(strain, dtype=float))
    return float(data["s"][1][0])


class Sweep:
    """A sweep's cases for its criteria: ms {label: measurements} of the ensemble means,
    est {label: estimates()} of the realisations (where missing, the ensemble mean's
    value without a standard error)."""

    def __init__(self, ms, est=None):
        self.ms = ms
        self.peak_ratio = {k: m["s_l_peak"] / m["s_l_steady"] for k, m in ms.items()}
        self.peak_strain = {k: m["s_l_peak_strain"] for k, m in ms.items()}
        # a peak that is only the tail of a decay from before strain 2e-4 is no surge
        self.surge = {k: m.get("s_l_surge", True) for k, m in ms.items()}
        self.note = {k: "" if self.surge[k] else " (no surge)" for k in ms}
        self.est = {k: self._estimates(k, (est or {}).get(k, {})) for k in ms}
        self.labels = sorted(ms, key=float) if all(_number(k) for k in ms) else list(ms)

    def _estimates(self, label, est):
        m = self.ms[label]
        own = {"s_l_peak_ratio": self.peak_ratio[label]}
        if "h_steady" in m:
            own["h_rest_growth"] = m["h_end_rest"] / m["h_steady"]
        return dict({k: estimate([v]) for k, v in own.items()}, **est)

    def have(self, *labels):
        return all(label in self.ms for label in labels)

    def text(self, label, key, fmt=".2f"):
        """The ensemble mean's value of key ± the realisations' SE, with the no-surge note
        for peaks."""
        value = self.peak_ratio[label] if key == "s_l_peak_ratio" else self.ms[label][key]
        note = self.note[label] if key.startswith("s_l_peak") else ""
        return with_se(value, self.est[label].get(key), fmt) + note


def _number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False
