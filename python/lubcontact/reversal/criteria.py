"""What a run must show to reproduce the paper: CRITERIA, one entry per shape
with its wording, the statement of docs/physics.rst it tests ("What the paper
reports, Reversal: ...": the section and its item), the paper's values with the precision they
are stated to, the thresholds of its qualitative part and its check.  Adding a
criterion is adding one entry.

A check is check(criterion, context) -> (measured text, shown) or None when its
cases are missing; the context of Fig. 1 is a Fig1 (the measurements and
estimates of the fastest rate, and every rate's ensemble), that of a sweep a
Sweep.  Where the paper states a value, the shape is shown when the paper's value
lies within the measured mean ± (2 SE + the paper's precision) (agrees()), and
the row prints the realisations' mean ± SE.  Qualitative shapes (signs,
orderings, monotonicity, a maximum rather than the tail of a decay) are decided
on the ensemble mean by the criterion's limits, and print that value with the
realisations' standard error of it.
"""

from typing import Callable, NamedTuple

import numpy as np

from .. import analysis
from .measure import SURGE_ABOVE, SURGE_WINDOW, Sweep, curve_se, estimate_text, estimates, \
    measurements, with_se
from .protocol import stokes_number


class Paper(NamedTuple):
    """A value the paper states, and the precision it states it to: value ± precision,
    or with log (a strain) value within a factor `precision`."""
    value: float
    precision: float
    log: bool = False


class Criterion(NamedTuple):
    figure: str     # "1", or the sweep ("2a", "2b", "2c", "3") whose cases it judges
    shape: str      # the reports' wording (with the reading of the paper's words)
    notes: str      # the statement of docs/physics.rst it tests
    check: Callable     # check(criterion, context) -> (measured, shown) or None
    limits: dict = {}   # the thresholds of its qualitative part
    paper: dict = {}    # {measurements() key: Paper} of the values the paper states


class Fig1(NamedTuple):
    """A Fig. 1 check's context: m, est: measurements() and estimates() at the fastest
    rate; means {rate: ensemble mean}, realisations {rate: [tables]}, rates sorted."""
    m: dict
    est: dict
    means: dict
    realisations: dict
    rates: list


def agrees(paper, est):
    """Whether the paper's value lies within the measured mean ± (2 SE + the precision
    the paper states it to); for strains, in decades."""
    if paper.log:
        value, precision = np.log10(paper.value), np.log10(paper.precision)
    else:
        value, precision = paper.value, paper.precision
    return bool(abs(est.mean - value) <= 2 * est.se + precision)


def paper_value_text(p):
    """One Paper value: 'value ± precision', or for a strain 'value (x/ factor)'."""
    return f"{p.value:g} (x/ {p.precision:g})" if p.log else f"{p.value:.3g} ± {p.precision:g}"


def paper_text(c):
    """The paper's values of a criterion as the report states them ('' if none)."""
    return " ".join(_prefix(k) + paper_value_text(p) for k, p in c.paper.items())


def _prefix(key):
    return "at strain " if key.endswith("_strain") else ""


def paper_check(c, est, also=True, note=""):
    """(measured, shown) of a criterion the paper states values for: shown when each
    agrees() and the qualitative part `also` holds."""
    measured = " ".join(_prefix(k) + estimate_text(est[k]) for k in c.paper) + note
    return measured, also and all(agrees(p, est[k]) for k, p in c.paper.items())


def stated(c, x):
    """The check of a criterion that is only the paper's values."""
    return paper_check(c, x.est)


def within(value, limits):
    return limits["lo"] <= value <= limits["hi"]


def evaluate(figure, context):
    """[(shape, measured, paper, shown)] of the criteria of a figure, in CRITERIA's order."""
    rows = []
    for c in CRITERIA.values():
        if c.figure == figure:
            result = c.check(c, context)
            if result is not None:
                rows.append((c.shape, result[0], paper_text(c), result[1]))
    return rows


def figure1_shapes(means, settings, realisations=None):
    """[(shape, measured, paper, shown)] of the Fig. 1 criteria at the fastest rate;
    means: {rate: ensemble mean}; realisations: {rate: [tables]} (default: each mean
    alone, so without a standard error)."""
    rates = sorted(means)
    realisations = realisations or {r: [means[r]] for r in rates}
    m = measurements(means[rates[-1]], settings)
    est = estimates(realisations[rates[-1]], settings)
    return evaluate("1", Fig1(m, est, means, realisations, rates))


def _rest_fabric(c, x):
    m, est, lim = x.m, x.est, c.limits
    return (f"A_12 {with_se(m['A_xy_steady'], est['A_xy_steady'], '.3f')} -> "
            f"{with_se(m['A_xy_end_rest'], est['A_xy_end_rest'], '.3f')}, Z_hmin "
            f"{with_se(m['Zhmin_steady'], est['Zhmin_steady'])} -> "
            f"{with_se(m['Zhmin_end_rest'], est['Zhmin_end_rest'])}",
            abs(m["A_xy_end_rest"] - m["A_xy_steady"])
            < lim["of_steady"] * abs(m["A_xy_steady"]) + lim["slack"])


def _surge(c, x):
    """The paper's height and strain, and (qualitative, on the ensemble mean) a maximum
    rather than the tail of a decay or a plateau."""
    m = x.m
    note = "" if m["s_l_surge"] else (
        f" (ensemble mean: against {m['s_l_before_max'] / m['s_l_steady']:.2f} x steady "
        f"before 2e-4: {'a decay' if m['s_l_peak'] < m['s_l_before_max'] else 'a plateau'}, "
        "no surge)")
    return paper_check(c, x.est, also=m["s_l_surge"], note=note)


def _collapse(c, x):
    """Rate independence of sigma/sigma_bar (on the means), with the combined SE of
    the two rates' realisations where they differ most."""
    if len(x.rates) < 2:
        return None
    rates = x.rates[:2]
    a, b = (x.means[r] for r in rates)
    ra, rb = (analysis.reversed_phase(t) for t in (a, b))
    sa = ra["s"] / analysis.steady_mean(a, "s")
    sb = rb["s"] / analysis.steady_mean(b, "s")
    # the two rates have different output points: compare on a's points
    late = ra["strain"] >= c.limits["from_strain"]
    if not late.any():
        spread, se = float("nan"), float("nan")
    else:
        diff = np.abs(sa[late] - np.interp(ra["strain"], rb["strain"], sb)[late])
        k = int(np.argmax(diff))
        spread = float(diff[k])
        at = ra["strain"][late][k:k + 1]
        se = float(np.hypot(*(curve_se(x.realisations[r], at) for r in rates)))
    return (f"max difference {spread:.2f} ± {se:.2g} for strain >= "
            f"{c.limits['from_strain']:g} between St {stokes_number(rates[0]):g} and "
            f"{stokes_number(rates[1]):g}", spread < c.limits["difference"])


def _monotonic(values, increasing):
    d = np.diff(values)
    return bool(np.all(d > 0) if increasing else np.all(d < 0))


def sweep_shapes(figure, ms, est=None):
    """[(shape, measured, paper, shown)] of the criteria of a sweep; ms: {label:
    measurements} of the ensemble means, est: {label: estimates()} (see Sweep).

    Shapes whose cases are not in ms are left out."""
    return evaluate(figure, Sweep(ms, est))


HMIN_ORDER = ("1e-2", "3e-3", "1e-3")


def _hmin_peak_strain(c, sw):
    if not sw.have(*HMIN_ORDER):
        return None
    ps = [sw.peak_strain[k] for k in HMIN_ORDER]
    return (" > ".join(sw.text(k, "s_l_peak_strain", ".2g") for k in HMIN_ORDER),
            all(sw.surge[k] for k in HMIN_ORDER) and ps[0] >= ps[1] >= ps[2] and ps[0] > ps[2])


def _hmin_peak_grows(c, sw):
    if not sw.have(*HMIN_ORDER):
        return None
    return (f"{sw.text('1e-2', 's_l_peak_ratio')} -> {sw.text('1e-3', 's_l_peak_ratio')} x steady",
            all(sw.surge[k] for k in HMIN_ORDER) and sw.peak_ratio["1e-3"] > sw.peak_ratio["1e-2"])


def _hmin_saturates(c, sw):
    if not sw.have(*HMIN_ORDER, "3e-4", "1e-4"):
        return None
    fine = abs(np.log10(sw.peak_strain["3e-4"] / sw.peak_strain["1e-4"]))
    coarse = abs(np.log10(sw.peak_strain["3e-3"] / sw.peak_strain["1e-3"]))
    return (f"decades moved 3e-4 -> 1e-4: {fine:.2f}, 3e-3 -> 1e-3: {coarse:.2f}",
            all(sw.surge.values()) and fine < coarse)


def _mu_small_strain(c, sw):
    if len(sw.ms) < 2:
        return None
    small = [sw.ms[k]["s_l_at_1e-3"] for k in sw.labels]
    spread = max(small) / min(small) if min(small) > 0 else float("inf")
    return f"max/min {spread:.2f} over mu_p " + ", ".join(sw.labels), spread < c.limits["spread"]


def _mu_large_strain(c, sw):
    if len(sw.ms) < 2:
        return None
    big = [sw.ms[k]["s_bar"] for k in sw.labels]
    return (" < ".join(sw.text(k, "s_bar", ".3g") for k in sw.labels),
            _monotonic(big, True) and big[-1] > c.limits["growth"] * big[0])


def _rep_steady_falls(c, sw):
    if len(sw.ms) < 2:
        return None
    return (" > ".join(sw.text(k, "s_bar", ".3g") for k in sw.labels)
            + " (k " + ", ".join(sw.labels) + ")",
            _monotonic([sw.ms[k]["s_bar"] for k in sw.labels], False))


def _rep_ratio_span(c, sw):
    repulsive = [k for k in sw.labels if float(k) > 0]
    if len(sw.ms) < 2 or len(repulsive) < 2:
        return None
    ratios = [sw.ms[k]["rep_ratio"] for k in repulsive]
    return (" ... ".join(sw.text(k, "rep_ratio", ".3g") for k in (repulsive[0], repulsive[-1])),
            ratios[-1] / max(ratios[0], 1e-300) >= c.limits["span"])


def _rep_peak_lost(c, sw):
    if len(sw.ms) < 2:
        return None
    first, last = sw.labels[0], sw.labels[-1]
    return (f"peak/steady {sw.text(first, 's_l_peak_ratio')} (k {first}) "
            f"-> {sw.text(last, 's_l_peak_ratio')} (k {last})",
            sw.peak_ratio[last] < min(c.limits["peak"], sw.peak_ratio[first]))


def _rests(check):
    """A Fig. 3 check, left out unless both rests are there."""
    return lambda c, sw: check(c, sw) if sw.have("full rest", "rest 0.01") else None


PEAK_LOST = 1.2     # below this x steady a sigma^l peak counts as lost
CRITERIA = {
    # Fig. 1, at the scale's fastest rate
    "steady_contact": Criterion(
        "1", "steady: contact share of shear stress, paper 'about 60 %' (phi 0.54) read as "
        "0.6 ± 0.1", "What the paper reports, Steady state: contact stress is the larger part of the shear stress "
        "(about 60 % at phi 0.54)", stated, paper=dict(contact_share=Paper(0.6, 0.1))),
    "steady_Zc": Criterion("1", "steady: Z_c, paper 'about 1.5' read as 1.5 ± 0.3",
                           "What the paper reports, Steady state: Z_c about 1.5", stated,
                           paper=dict(Zc_steady=Paper(1.5, 0.3))),
    "steady_P": Criterion(
        "1", "steady: P dominated by P^c", "What the paper reports, Steady state: P dominated by its contact part",
        lambda c, x: (f"P^c/P = {with_se(x.m['Pc_share'], x.est['Pc_share'])}",
                      x.m["Pc_share"] > c.limits["contact_share"]), dict(contact_share=0.5)),
    "steady_open_close": Criterion(
        "1", "steady: sigma^l opening / closing, paper 'equals' read as 1.0 ± 0.2",
        "What the paper reports, Steady state: sigma^l_opening equals sigma^l_closing", stated,
        paper=dict(open_close_ratio=Paper(1.0, 0.2))),
    "rest_Zc": Criterion(
        "1", "rest: Z_c drops to about zero", "What the paper reports, Cessation: Z_c drops to about zero",
        lambda c, x: (f"{with_se(x.m['Zc_steady'], x.est['Zc_steady'])} -> "
                      f"{with_se(x.m['Zc_end_rest'], x.est['Zc_end_rest'])}",
                      x.m["Zc_end_rest"] < c.limits["of_steady"] * x.m["Zc_steady"]),
        dict(of_steady=0.3)),
    "rest_fabric": Criterion("1", "rest: A_12 and Z_hmin stay",
                             "What the paper reports, Cessation: A_12 and Z_hmin stay constant", _rest_fabric,
                             dict(of_steady=0.3, slack=0.005)),
    "reversal_resumes": Criterion(
        "1", "reversal: sigma^l at strain 1e-4 / steady, paper 'resumes its steady magnitude' "
        "read as 1.0 ± 0.3", "What the paper reports, Reversal: sigma^l resumes its steady magnitude for strains "
        "<= 1e-4", stated, paper={"s_l_ratio_1e-4": Paper(1.0, 0.3)}),
    "reversal_surge": Criterion(
        "1", "reversal: sigma^l surge, paper 'about 50 % above [steady] near 1e-3' read as "
        "peak/steady 1.5 ± 0.25 at a strain within a factor 3 of 1e-3 (the maximum from 2e-4 "
        "to 0.1, at least 20% above everything before 2e-4)",
        "What the paper reports, Reversal: then surges to a peak about 50 % above it near strain 1e-3", _surge,
        dict(window=SURGE_WINDOW, above=SURGE_ABOVE, peak=PEAK_LOST),
        dict(s_l_peak_ratio=Paper(1.5, 0.25), s_l_peak_strain=Paper(1e-3, 3.0, log=True))),
    "reversal_Zhmin": Criterion(
        "1", "reversal: Z_hmin minimum, paper 'near 1e-2' read as a strain within a factor 3 "
        "of 1e-2", "What the paper reports, Reversal: Z_hmin falls to a minimum near 1e-2",
        lambda c, x: paper_check(c, x.est, note=f" (Z_hmin {with_se(x.m['Zhmin_min'], x.est['Zhmin_min'])})"),
        paper=dict(Zhmin_min_strain=Paper(1e-2, 3.0, log=True))),
    "reversal_P_l": Criterion(
        "1", "reversal: P^l tensile in that window", "What the paper reports, Reversal: P^l turns tensile in that window",
        lambda c, x: (f"min P^l/P = {with_se(x.m['Pl_min_share'], x.est['Pl_min_share'])} at "
                      f"{x.m['P_l_min_strain']:.2g}", x.m["P_l_min"] < c.limits["below"]),
        dict(below=0.0)),
    "reversal_A_sign": Criterion(
        "1", "reversal: A_12 changes sign at strain O(1)",
        "What the paper reports, Reversal: at strains of order one A_12 changes sign",
        lambda c, x: (f"at {with_se(x.m['A_xy_sign_change_strain'], x.est['A_xy_sign_change_strain'], '.2g')}",
                      within(x.m["A_xy_sign_change_strain"], c.limits)), dict(lo=0.05, hi=3.0)),
    "reversal_recovers": Criterion(
        "1", "reversal: Z_c and sigma^c recover", "What the paper reports, Reversal: Z_c and sigma^c recover",
        lambda c, x: (f"Z_c {with_se(x.m['Zc_end'], x.est['Zc_end'])}, sigma^c/sigma_bar "
                      f"{with_se(x.m['s_c_end_share'], x.est['s_c_end_share'])} at the end",
                      x.m["Zc_end"] > c.limits["of_steady"] * x.m["Zc_steady"]),
        dict(of_steady=0.6)),
    "reversal_minimum": Criterion(
        "1", "reversal: total stress non-monotonic (minimum)",
        "What the paper reports, Reversal: the total stress is non-monotonic",
        lambda c, x: (f"min sigma/sigma_bar = {with_se(x.m['s_min_share'], x.est['s_min_share'])} "
                      f"at {x.m['s_min_strain']:.2g}",
                      x.m["s_min"] < c.limits["of_steady"] * x.m["s_bar"]), dict(of_steady=0.95)),
    "rate_collapse": Criterion(
        "1", "rate independence: sigma/sigma_bar collapses", "What the paper reports, Reversal: [the total stress] "
        "collapses for different shear rates when scaled by its steady value", _collapse,
        dict(from_strain=0.1, difference=0.3)),
    # Fig. 2(a): h_min
    "hmin_peak_strain": Criterion(
        "2a", "h_min 1e-2 -> 1e-3: the peak strain falls",
        "What the paper reports, h_min 1e-2 -> 1e-3 d: the peak strain scale falls about linearly", _hmin_peak_strain),
    "hmin_peak_grows": Criterion("2a", "h_min 1e-2 -> 1e-3: the peak grows",
                                 "What the paper reports, h_min 1e-2 -> 1e-3 d: the peak grows", _hmin_peak_grows),
    "hmin_saturates": Criterion("2a", "h_min near 1e-4: the peak strain saturates",
                                "What the paper reports, h_min: near 1e-4 it saturates", _hmin_saturates),
    # Fig. 2(b): mu_p
    "mu_small_strain": Criterion(
        "2b", "mu_p 0 -> 1: small-strain (sigma^l at 1e-3) insensitive",
        "What the paper reports, mu_p 0 -> 1: small-strain response insensitive", _mu_small_strain, dict(spread=1.5)),
    "mu_large_strain": Criterion(
        "2b", "mu_p 0 -> 1: large-strain (steady) stress grows strongly",
        "What the paper reports, mu_p 0 -> 1: large-strain stress grows strongly", _mu_large_strain, dict(growth=1.5)),
    # Fig. 2(c): repulsion k
    "rep_steady_falls": Criterion("2c", "repulsion: steady stress falls as k grows",
                                  "What the paper reports, Repulsion: steady stress falls as k grows", _rep_steady_falls),
    "rep_ratio_span": Criterion(
        "2c", "repulsion: sigma^r/sigma^c spans about two decades",
        "Repulsion: the paper quantifies k by the ratio of steady repulsive to contact stress",
        _rep_ratio_span, dict(span=30.0)),
    "rep_peak_lost": Criterion("2c", "repulsion: the microfragile sigma^l peak is lost as k grows",
                               "What the paper reports, Repulsion: the microfragile peak is lost", _rep_peak_lost,
                               dict(peak=PEAK_LOST)),
    # Fig. 3: large k, full and very short rest
    "full_rest_h_grows": Criterion(
        "3", "large k, full rest: <h> grows during the rest, paper '0.06 d to 0.08 d' read as "
        "end/start 1.33 ± 0.15", "What the paper reports, Repulsion: the microfragile peak is lost (the paper's "
        "Fig. 3(a): <h> grows from about 0.06 d to 0.08 d during the rest)",
        _rests(lambda c, sw: paper_check(
            c, sw.est["full rest"],
            note=f" ({sw.ms['full rest']['h_steady']:.4f} -> {sw.ms['full rest']['h_end_rest']:.4f})")),
        paper=dict(h_rest_growth=Paper(4 / 3, 0.15))),
    "full_rest_no_surge": Criterion(
        "3", "large k, full rest: no sigma^l surge", "What the paper reports, Repulsion: the microfragile peak is lost",
        _rests(lambda c, sw: (f"peak/steady {sw.text('full rest', 's_l_peak_ratio')}",
                              sw.peak_ratio["full rest"] < c.limits["peak"]
                              or not sw.surge["full rest"])), dict(peak=PEAK_LOST)),
    "short_rest_surge": Criterion(
        "3", "large k, rest 0.01: the sigma^l surge comes back, paper 'about +100 %' read as "
        "peak/steady 2.0 ± 0.25, above the full rest's", "What the paper reports, Repulsion: it comes back (about "
        "+100 % in sigma^l) after a very short rest (strain 0.01)",
        _rests(lambda c, sw: paper_check(
            c, sw.est["rest 0.01"], note=sw.note["rest 0.01"],
            also=sw.surge["rest 0.01"] and sw.peak_ratio["rest 0.01"] > sw.peak_ratio["full rest"])),
        paper=dict(s_l_peak_ratio=Paper(2.0, 0.25))),
}
