"""The reports: the shapes of physics-notes section 7 measured on the ensembles,
as DIR/report.md (Fig. 1) and DIR/report_fig<F>.md (the sweeps).

What a run must show to reproduce the paper is the table CRITERIA below, one
entry per shape with its thresholds and the statement of the physics notes it
tests (physics-notes.md of the project's design notes, shared/design/ beside
the repository; "7 Reversal" is the item "Reversal" of its section 7).

Every number of measurements() is measured on each realisation as well as on
the ensemble mean; estimates() gives their mean ± standard error over the
realisations (ddof 1, / sqrt(n); strains in decades, as their geometric mean).
Where the paper states a value, the criterion's `paper` gives it with the
precision it is stated to (Paper: value ± precision, or for strains value
within a factor), and the shape is shown when the paper's value lies within
the measured mean ± (2 SE + that precision) (agrees()); the row prints the
realisations' mean ± SE and the paper's value.  Qualitative shapes (signs,
orderings, monotonicity, a maximum rather than the tail of a decay) are decided
on the ensemble mean by their `limits` as before, and print that value with
the realisations' standard error of it.
"""

import os
from typing import NamedTuple

import numpy as np

from .. import analysis, compare
from .accuracy import benchmark_accuracy_text
from .cost import cost_text
from .protocol import SWEEPS, stokes_number


class Paper(NamedTuple):
    """A value the paper states, and the precision it states it to: value ± precision,
    or with log (a strain) value within a factor `precision`."""
    value: float
    precision: float
    log: bool = False


class Criterion(NamedTuple):
    shape: str      # the reports' wording (with the reading of the paper's words)
    limits: dict    # the thresholds of its qualitative part
    notes: str      # the physics-notes statement it tests
    paper: dict = {}    # {measurements() key: Paper} of the values the paper states


# A sigma^l surge after reversal: a maximum over the strains of window, above
# everything before the window by more than `above` (the qualitative part of
# "reversal_surge"); below `peak` x steady a sigma^l peak counts as lost.
SURGE = dict(window=(2e-4, 0.1), above=0.2, peak=1.2)
# the strains over which measurements() averages sigma^l after reversal (its plateau)
PLATEAU = (3e-4, 1e-2)

CRITERIA = {
    # Fig. 1, at the scale's fastest rate
    "steady_contact": Criterion(
        "steady: contact share of shear stress, paper 'about 60 %' (phi 0.54) read as 0.6 ± 0.1",
        {}, "7 Steady state: contact stress is the larger part of the shear stress (about 60 % "
        "at phi 0.54)", dict(contact_share=Paper(0.6, 0.1))),
    "steady_Zc": Criterion("steady: Z_c, paper 'about 1.5' read as 1.5 ± 0.3", {},
                           "7 Steady state: Z_c about 1.5", dict(Zc_steady=Paper(1.5, 0.3))),
    "steady_P": Criterion("steady: P dominated by P^c", dict(contact_share=0.5),
                          "7 Steady state: P dominated by its contact part"),
    "steady_open_close": Criterion(
        "steady: sigma^l opening / closing, paper 'equals' read as 1.0 ± 0.2", {},
        "7 Steady state: sigma^l_opening equals sigma^l_closing",
        dict(open_close_ratio=Paper(1.0, 0.2))),
    "rest_Zc": Criterion("rest: Z_c drops to about zero", dict(of_steady=0.3),
                         "7 Cessation: Z_c drops to about zero"),
    "rest_fabric": Criterion("rest: A_12 and Z_hmin stay", dict(of_steady=0.3, slack=0.005),
                             "7 Cessation: A_12 and Z_hmin stay constant"),
    "reversal_resumes": Criterion(
        "reversal: sigma^l at strain 1e-4 / steady, paper 'resumes its steady magnitude' read "
        "as 1.0 ± 0.3", {},
        "7 Reversal: sigma^l resumes its steady magnitude for strains <= 1e-4",
        {"s_l_ratio_1e-4": Paper(1.0, 0.3)}),
    "reversal_surge": Criterion(
        "reversal: sigma^l surge, paper 'about 50 % above [steady] near 1e-3' read as "
        "peak/steady 1.5 ± 0.25 at a strain within a factor 3 of 1e-3 (the maximum from 2e-4 "
        "to 0.1, at least 20% above everything before 2e-4)", dict(SURGE),
        "7 Reversal: then surges to a peak about 50 % above it near strain 1e-3",
        dict(s_l_peak_ratio=Paper(1.5, 0.25), s_l_peak_strain=Paper(1e-3, 3.0, log=True))),
    "reversal_Zhmin": Criterion(
        "reversal: Z_hmin minimum, paper 'near 1e-2' read as a strain within a factor 3 of 1e-2",
        {}, "7 Reversal: Z_hmin falls to a minimum near 1e-2",
        dict(Zhmin_min_strain=Paper(1e-2, 3.0, log=True))),
    "reversal_P_l": Criterion("reversal: P^l tensile in that window", dict(below=0.0),
                              "7 Reversal: P^l turns tensile in that window"),
    "reversal_A_sign": Criterion("reversal: A_12 changes sign at strain O(1)",
                                 dict(lo=0.05, hi=3.0),
                                 "7 Reversal: at strains of order one A_12 changes sign"),
    "reversal_recovers": Criterion("reversal: Z_c and sigma^c recover", dict(of_steady=0.6),
                                   "7 Reversal: Z_c and sigma^c recover"),
    "reversal_minimum": Criterion("reversal: total stress non-monotonic (minimum)",
                                  dict(of_steady=0.95),
                                  "7 Reversal: the total stress is non-monotonic"),
    "rate_collapse": Criterion(
        "rate independence: sigma/sigma_bar collapses", dict(from_strain=0.1, difference=0.3),
        "7 Reversal: [the total stress] collapses for different shear rates when scaled by "
        "its steady value"),
    # Fig. 2(a): h_min
    "hmin_peak_strain": Criterion(
        "h_min 1e-2 -> 1e-3: the peak strain falls", {},
        "7 h_min 1e-2 -> 1e-3 d: the peak strain scale falls about linearly"),
    "hmin_peak_grows": Criterion("h_min 1e-2 -> 1e-3: the peak grows", {},
                                 "7 h_min 1e-2 -> 1e-3 d: the peak grows"),
    "hmin_saturates": Criterion("h_min near 1e-4: the peak strain saturates", {},
                                "7 h_min: near 1e-4 it saturates"),
    # Fig. 2(b): mu_p
    "mu_small_strain": Criterion(
        "mu_p 0 -> 1: small-strain (sigma^l at 1e-3) insensitive", dict(spread=1.5),
        "7 mu_p 0 -> 1: small-strain response insensitive"),
    "mu_large_strain": Criterion(
        "mu_p 0 -> 1: large-strain (steady) stress grows strongly", dict(growth=1.5),
        "7 mu_p 0 -> 1: large-strain stress grows strongly"),
    # Fig. 2(c): repulsion k
    "rep_steady_falls": Criterion("repulsion: steady stress falls as k grows", {},
                                  "7 Repulsion: steady stress falls as k grows"),
    "rep_ratio_span": Criterion(
        "repulsion: sigma^r/sigma^c spans about two decades", dict(span=30.0),
        "4 Repulsion: the paper quantifies k by the ratio of steady repulsive to contact stress"),
    "rep_peak_lost": Criterion("repulsion: the microfragile sigma^l peak is lost as k grows",
                               dict(peak=SURGE["peak"]),
                               "7 Repulsion: the microfragile peak is lost"),
    # Fig. 3: large k, full and very short rest
    "full_rest_h_grows": Criterion(
        "large k, full rest: <h> grows during the rest, paper '0.06 d to 0.08 d' read as "
        "end/start 1.33 ± 0.15", {},
        "7 Repulsion: the microfragile peak is lost (the paper's Fig. 3(a): <h> grows from "
        "about 0.06 d to 0.08 d during the rest)", dict(h_rest_growth=Paper(4 / 3, 0.15))),
    "full_rest_no_surge": Criterion("large k, full rest: no sigma^l surge",
                                    dict(peak=SURGE["peak"]),
                                    "7 Repulsion: the microfragile peak is lost"),
    "short_rest_surge": Criterion(
        "large k, rest 0.01: the sigma^l surge comes back, paper 'about +100 %' read as "
        "peak/steady 2.0 ± 0.25, above the full rest's", {},
        "7 Repulsion: it comes back (about +100 % in sigma^l) after a very short rest "
        "(strain 0.01)", dict(s_l_peak_ratio=Paper(2.0, 0.25))),
}
LIMITS = {name: c.limits for name, c in CRITERIA.items()}


def within(value, limits):
    return limits["lo"] <= value <= limits["hi"]


class Estimate(NamedTuple):
    """Mean and standard error of a measurement over n realisations (in decades, of
    log10 of the values, when log)."""
    mean: float
    se: float
    n: int
    log: bool = False


def estimate(values, log=False):
    """Estimate of per-realisation values: mean, SE (ddof 1, / sqrt(n); 0 for one)."""
    v = np.asarray(values, dtype=float)
    if log:
        with np.errstate(divide="ignore", invalid="ignore"):
            v = np.log10(v)
    se = float(np.std(v, ddof=1) / np.sqrt(len(v))) if len(v) > 1 else 0.0
    return Estimate(float(np.mean(v)), se, len(v), log)


def estimates(tables, settings=None):
    """{key: Estimate} of every number measurements() gives, over the realisations
    (tables); strains (keys ending in _strain) as their geometric mean, in decades."""
    per = [measurements(t, settings) for t in tables]
    keys = [k for k in per[0] if all(k in p for p in per)]
    return {k: estimate([p[k] for p in per], k.endswith("_strain")) for k in keys}


def agrees(paper, est):
    """Whether the paper's value lies within the measured mean ± (2 SE + the precision
    the paper states it to); for strains, in decades."""
    if paper.log:
        value, precision = np.log10(paper.value), np.log10(paper.precision)
    else:
        value, precision = paper.value, paper.precision
    return bool(abs(est.mean - value) <= 2 * est.se + precision)


def estimate_text(est):
    """'mean ± SE' of an Estimate (a strain: its geometric mean ± SE in decades)."""
    if est.log:
        return f"{10 ** est.mean:.2g} ± {est.se:.2g} dec"
    return f"{est.mean:.3g} ± {est.se:.2g}"


def paper_text(name):
    """The paper's values of a criterion as the report states them ('' if none)."""
    return " ".join(_prefix(k) + paper_value_text(p) for k, p in CRITERIA[name].paper.items())


def paper_value_text(p):
    """One Paper value: 'value ± precision', or for a strain 'value (x/ factor)'."""
    return f"{p.value:g} (x/ {p.precision:g})" if p.log else f"{p.value:.3g} ± {p.precision:g}"


def _prefix(key):
    return "at strain " if key.endswith("_strain") else ""


def with_se(value, est, fmt=".2f"):
    """A value decided on the ensemble mean, with the realisations' SE of it."""
    if est is None:
        return f"{value:{fmt}}"
    return f"{value:{fmt}} ± {est.se:.2g}" + (" dec" if est.log else "")


def paper_check(name, est, also=True, note=""):
    """(name, measured, shown) of a criterion the paper states values for: shown when
    each agrees() and the qualitative part `also` holds."""
    keys = CRITERIA[name].paper
    measured = " ".join(_prefix(k) + estimate_text(est[k]) for k in keys) + note
    return name, measured, also and all(agrees(p, est[k]) for k, p in keys.items())


def shapes(checks):
    """[(shape, measured, paper, shown)] of [(criterion name, measured, shown)]."""
    return [(CRITERIA[name].shape, measured, paper_text(name), shown)
            for name, measured, shown in checks]


def shape_table(rows):
    """The report's table of [(shape, measured, paper, shown)]."""
    return (["| shape (physics-notes section 7) | measured (mean ± SE) | paper | shown? |",
             "| --- | --- | --- | --- |"]
            + [f"| {shape} | {measured} | {paper or '-'} | {'yes' if shown else 'no'} |"
               for shape, measured, paper, shown in rows])


def ratio(a, b):
    """a / b, with inf (or nan for 0/0) instead of an error when b is 0."""
    if b == 0:
        return float("nan") if a == 0 else float("inf") * np.sign(a)
    return a / b


def measurements(mean, settings):
    """The section-7 shapes as numbers, from the ensemble mean of one rate."""
    s_bar = analysis.steady_mean(mean, "s")
    p_bar = analysis.steady_mean(mean, "P")
    rev = analysis.reversed_phase(mean)
    strain = rev["strain"]
    m = dict(s_bar=s_bar, P_bar=p_bar,
             contact_share=analysis.steady_mean(mean, "s_c") / s_bar,
             Pc_share=analysis.steady_mean(mean, "P_c") / p_bar,
             Zc_steady=analysis.steady_mean(mean, "Zc"),
             Zhmin_steady=analysis.steady_mean(mean, "Zhmin"),
             A_xy_steady=analysis.steady_mean(mean, "A_xy"),
             open_close_ratio=analysis.steady_mean(mean, "s_lo") / analysis.steady_mean(mean, "s_lc"))
    rest = mean["phase"] == analysis.PHASE_REST
    m["Zc_end_rest"] = float(mean["Zc"][rest][-1])
    m["Zhmin_end_rest"] = float(mean["Zhmin"][rest][-1])
    m["A_xy_end_rest"] = float(mean["A_xy"][rest][-1])
    m["s_l_steady"] = analysis.steady_mean(mean, "s_l")
    m["s_l_at_1e-4"] = analysis.value_at(strain, rev["s_l"], 1e-4)
    # from 2e-4: the paper's surge follows the resumption of the steady value at <= 1e-4
    lo, hi = SURGE["window"]
    m["s_l_peak_strain"], m["s_l_peak"] = analysis.peak(strain, rev["s_l"], lo=lo, hi=hi)
    # a surge is a maximum a good way above every point before the window (the paper's
    # rises by half), not the tail of a decay into it nor a plateau that began earlier
    before = strain < lo
    m["s_l_before_max"] = float(np.max(rev["s_l"][before])) if before.any() else float("nan")
    m["s_l_surge"] = bool(not before.any()
                          or m["s_l_peak"] > (1 + SURGE["above"]) * m["s_l_before_max"])
    m["Zhmin_min_strain"], m["Zhmin_min"] = analysis.minimum(strain, rev["Zhmin"], hi=0.5)
    m["P_l_min_strain"], m["P_l_min"] = analysis.minimum(strain, rev["P_l"], lo=1e-5, hi=0.1)
    m["s_min_strain"], m["s_min"] = analysis.minimum(strain, rev["s"], lo=1e-3)
    m["A_xy_sign_change_strain"] = analysis.first_crossing(strain, rev["A_xy"])
    m["s_l_at_1e-3"] = analysis.value_at(strain, rev["s_l"], 1e-3)
    m["rep_ratio"] = ratio(analysis.steady_mean(mean, "s_r"), analysis.steady_mean(mean, "s_c"))
    m["h_steady"] = analysis.steady_mean(mean, "h")
    m["h_end_rest"] = float(mean["h"][rest][-1])
    m["s_end_share"] = float(rev["s"][-1] / s_bar)
    m["Zc_end"] = float(rev["Zc"][-1])
    m["s_c_end_share"] = float(rev["s_c"][-1] / s_bar)
    m.update(ratios(m, strain, rev))
    if "spin" in mean:
        m["spin_steady"] = analysis.steady_mean(mean, "spin")
        m["spin_at_1e-2"] = analysis.value_at(strain, rev["spin"], 1e-2)
    if "Zc_P" in mean:
        m["Zc_P_steady"] = analysis.steady_mean(mean, "Zc_P")
    return m


def ratios(m, strain, rev):
    """The measurements the criteria compare, as shares of their steady values."""
    s_l = m["s_l_steady"]
    plateau = (strain >= PLATEAU[0]) & (strain <= PLATEAU[1])
    early = (strain >= 1e-5) & (strain < SURGE["window"][0])
    return {"s_l_ratio_1e-5": analysis.value_at(strain, rev["s_l"], 1e-5) / s_l,
            # the lowest sigma^l before the surge window: a dip the surge would rise from
            "s_l_early_min_ratio": (float(np.min(rev["s_l"][early])) / s_l
                                    if early.any() else float("nan")),
            "s_l_ratio_1e-4": m["s_l_at_1e-4"] / s_l,
            "s_l_peak_ratio": m["s_l_peak"] / s_l,
            "s_l_plateau_ratio": (float(np.mean(rev["s_l"][plateau])) / s_l
                                  if plateau.any() else float("nan")),
            # which parts carry sigma^l over the plateau's strains
            "s_ln_plateau_share": share(rev, "s_ln", "s_l", plateau),
            "s_lo_plateau_share": share(rev, "s_lo", "s_l", plateau),
            "s_l_share": s_l / m["s_bar"],
            "Pl_min_share": m["P_l_min"] / m["P_bar"], "s_min_share": m["s_min"] / m["s_bar"],
            "h_rest_growth": m["h_end_rest"] / m["h_steady"]}


def share(table, part, whole, rows):
    """sum of a part over sum of the whole over the rows (nan without rows or columns)."""
    if not rows.any() or part not in table or whole not in table:
        return float("nan")
    return float(np.sum(table[part][rows]) / np.sum(table[whole][rows]))


SHOWN_RULE = ("Where the paper states a value (column paper, as read in the shape's wording), "
              "the number is the realisations' mean and the shape is shown when the paper's "
              "value lies within it ± (2 SE + the paper's precision); strains are geometric "
              "means ± SE in decades (dec), and x/ 3 means within a factor 3. Elsewhere the "
              "shape is decided on the ensemble mean, whose value is given.")


def wall_text(walls):
    if walls is None:
        return ("Wall time of the runs: not measured here (redrawn with --no-run from the "
                "output of an earlier run).")
    return f"Wall time of the runs started by this invocation: {walls:.0f} s."


def figure1_shapes(means, settings, realisations=None):
    """[(shape, measured, paper, shown)] of the Fig. 1 criteria at the fastest rate;
    means: {rate: ensemble mean}; realisations: {rate: [tables]} (default: each mean
    alone, so without a standard error)."""
    rates = sorted(means)
    realisations = realisations or {r: [means[r]] for r in rates}
    m = measurements(means[rates[-1]], settings)
    est = estimates(realisations[rates[-1]], settings)
    checks = [paper_check("steady_contact", est), paper_check("steady_Zc", est),
              ("steady_P", f"P^c/P = {with_se(m['Pc_share'], est['Pc_share'])}",
               m["Pc_share"] > LIMITS["steady_P"]["contact_share"]),
              paper_check("steady_open_close", est)]
    checks += rest_checks(m, est)
    checks += [paper_check("reversal_resumes", est), surge_check(m, est),
               paper_check("reversal_Zhmin", est,
                           note=f" (Z_hmin {with_se(m['Zhmin_min'], est['Zhmin_min'])})")]
    checks += reversal_checks(m, est)
    if len(rates) > 1:
        checks.append(collapse_check(means, realisations, rates[:2]))
    return shapes(checks)


def rest_checks(m, est):
    """The qualitative cessation criteria, on the ensemble mean."""
    fabric = LIMITS["rest_fabric"]
    return [
        ("rest_Zc", f"{with_se(m['Zc_steady'], est['Zc_steady'])} -> "
         f"{with_se(m['Zc_end_rest'], est['Zc_end_rest'])}",
         m["Zc_end_rest"] < LIMITS["rest_Zc"]["of_steady"] * m["Zc_steady"]),
        ("rest_fabric", f"A_12 {with_se(m['A_xy_steady'], est['A_xy_steady'], '.3f')} -> "
         f"{with_se(m['A_xy_end_rest'], est['A_xy_end_rest'], '.3f')}, Z_hmin "
         f"{with_se(m['Zhmin_steady'], est['Zhmin_steady'])} -> "
         f"{with_se(m['Zhmin_end_rest'], est['Zhmin_end_rest'])}",
         abs(m["A_xy_end_rest"] - m["A_xy_steady"])
         < fabric["of_steady"] * abs(m["A_xy_steady"]) + fabric["slack"])]


def surge_check(m, est):
    """The sigma^l surge: the paper's height and strain, and (qualitative, on the
    ensemble mean) a maximum rather than the tail of a decay or a plateau."""
    note = "" if m["s_l_surge"] else (
        f" (ensemble mean: against {m['s_l_before_max'] / m['s_l_steady']:.2f} x steady "
        f"before 2e-4: {'a decay' if m['s_l_peak'] < m['s_l_before_max'] else 'a plateau'}, "
        "no surge)")
    return paper_check("reversal_surge", est, also=m["s_l_surge"], note=note)


def reversal_checks(m, est):
    """The qualitative criteria after reversal, on the ensemble mean."""
    return [
        ("reversal_P_l", f"min P^l/P = {with_se(m['Pl_min_share'], est['Pl_min_share'])} at "
         f"{m['P_l_min_strain']:.2g}", m["P_l_min"] < LIMITS["reversal_P_l"]["below"]),
        ("reversal_A_sign",
         f"at {with_se(m['A_xy_sign_change_strain'], est['A_xy_sign_change_strain'], '.2g')}",
         within(m["A_xy_sign_change_strain"], LIMITS["reversal_A_sign"])),
        ("reversal_recovers", f"Z_c {with_se(m['Zc_end'], est['Zc_end'])}, sigma^c/sigma_bar "
         f"{with_se(m['s_c_end_share'], est['s_c_end_share'])} at the end",
         m["Zc_end"] > LIMITS["reversal_recovers"]["of_steady"] * m["Zc_steady"]),
        ("reversal_minimum", f"min sigma/sigma_bar = {with_se(m['s_min_share'], est['s_min_share'])} "
         f"at {m['s_min_strain']:.2g}",
         m["s_min"] < LIMITS["reversal_minimum"]["of_steady"] * m["s_bar"])]


def collapse_check(means, realisations, rates):
    """Rate independence of sigma/sigma_bar (on the means), with the combined SE of
    the two rates' realisations where they differ most."""
    collapse = LIMITS["rate_collapse"]
    a, b = (means[r] for r in rates)
    ra, rb = (analysis.reversed_phase(x) for x in (a, b))
    sa = ra["s"] / analysis.steady_mean(a, "s")
    sb = rb["s"] / analysis.steady_mean(b, "s")
    # the two rates have different output points: compare on a's points
    late = ra["strain"] >= collapse["from_strain"]
    if not late.any():
        spread, se = float("nan"), float("nan")
    else:
        diff = np.abs(sa[late] - np.interp(ra["strain"], rb["strain"], sb)[late])
        k = int(np.argmax(diff))
        spread = float(diff[k])
        at = ra["strain"][late][k:k + 1]
        se = float(np.hypot(*(curve_se(realisations[r], at) for r in rates)))
    return ("rate_collapse", f"max difference {spread:.2f} ± {se:.2g} for strain >= "
            f"{collapse['from_strain']:g} between St {stokes_number(rates[0]):g} and "
            f"{stokes_number(rates[1]):g}", spread < collapse["difference"])


def curve_se(tables, strain):
    """The realisations' standard error of sigma / steady sigma after reversal at strain."""
    if len(tables) < 2:
        return 0.0
    _, data = compare.ensemble(dict(enumerate(tables)), np.asarray(strain, dtype=float))
    return float(data["s"][1][0])


# what the report says of the deck's model (in.reversal's variable model)
STOCK_MODEL_TEXT = (
    "Model `stock`: LAMMPS's own pair styles (hybrid/overlay gran/hooke/history and "
    "lubricate/poly, examples/reversal/model_stock.lmp) with the parameters of `base` "
    "translated, what a LAMMPS user had when the paper was written; not a correct "
    "reference (lubricate/poly is one-sided for unequal spheres, LAMMPS issue 1933, and "
    "offsets the spins under fix deform). It measures s, s_l, s_c, P, P_l, P_c, Z_c and the "
    "spin only: the shapes that need the other columns read nan, and there are no PDF(h) "
    "snapshots.")


def figure1_report(means, settings, scale, outdir, figure_paths, walls, snapshots=(), cost=None,
                   realisations=None, model=None, convergence=None):
    """DIR/report.md of the Fig. 1 run: the section-7 shapes, snapshots, the cost;
    realisations: {rate: [tables]} whose spread gives the standard errors; model:
    in.reversal's model if given to the deck (None: lubcontact); convergence: the
    lines of the Stokes-number table (convergence.write, DIR/convergence.*)."""
    rates = sorted(means)
    n = len(realisations[rates[-1]]) if realisations else 1
    lines = [f"# Shear reversal, scale `{scale}`", "",
             f"N = {settings['N']}, phi = {settings['phi']}, St = "
             + ", ".join(f"{stokes_number(r):g}" for r in rates)
             + f", dt = {settings['dt']}, pre-shear strain {settings['pre_strain']}, rest "
             f"{settings['rest_strain']}/gdot, {settings['realisations']} realisations per rate; "
             f"parameters: potentials/ness_sun.lubcontact `base`. " + wall_text(walls), "",
             *([STOCK_MODEL_TEXT, ""] if model == "stock" else []),
             f"Numbers below are for St = {stokes_number(rates[-1]):g}, ± the standard error "
             f"over its {n} realisations. {SHOWN_RULE}", "",
             *shape_table(figure1_shapes(means, settings, realisations))]
    lines += ["", "Figures: " + ", ".join(f"`{os.path.basename(p)}`" for p in figure_paths), ""]
    if convergence:
        lines += ["## Stokes-number convergence", "",
                  "The faster rates against the slowest (`convergence.md`, "
                  "`python3 -m lubcontact.reversal.convergence`):", "", *convergence[2:], "",
                  "![St convergence](convergence.png)", ""]
    if snapshots:
        lines += [f"Snapshots (LAMMPS `dump image` of realisation 1 at St {stokes_number(rates[-1]):g}: "
                  "spheres at their diameters, coloured by their number of touching neighbours "
                  "from `compute contact/atom`, blue 0, green 2, orange 4, red 6 or more). "
                  "Debian's LAMMPS draws bonds only for molecular atom styles, so the contact "
                  "network itself (lines between touching centres) is not drawn; the colours "
                  "show it per particle.", ""]
        for path, moment in snapshots:
            lines += [f"![{moment}]({os.path.basename(path)})", f"*{moment}*", ""]
    if cost:
        lines += [cost_text(cost), ""]
    if scale == "quick":
        inertia = (f"after reversal the rate follows the strain, gdot clamp(s/"
                   f"{settings['ramp_strain']:g}, {settings['ramp_floor']:g}, 1), so the "
                   f"transient there is that of the Stokes limit (performance.md section 6)"
                   if settings["ramp"] else
                   "right after reversal the particles need a strain of order St x 1e-3 to "
                   "lose the imposed affine velocity, which shows as a lubrication transient "
                   "before 1e-4")
        lines += [f"What the quick scale costs in accuracy against the paper's protocol: "
                  f"N = {settings['N']} instead of 5000 (noise, finite size), St up to "
                  f"{stokes_number(max(rates)):g} instead of < 1e-2 in the pre-shear (inertia; {inertia}), "
                  f"a rest of {settings['rest_strain']}/gdot instead of 2/gdot, and "
                  f"{settings['realisations']} realisations per rate instead of 20.", ""]
        text = benchmark_accuracy_text(settings, rates)
        if text:
            lines += [text, ""]
    path = os.path.join(outdir, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


# The sweep report's table: (header, value from a case's measurements)
SWEEP_COLUMNS = [
    ("sigma_bar", lambda m: f"{m['s_bar']:.3g}"),
    ("sigma^c/sigma", lambda m: f"{m['contact_share']:.2f}"),
    ("sigma^r/sigma^c", lambda m: f"{m['rep_ratio']:.3g}"),
    ("sigma^l(1e-4)/steady", lambda m: f"{m['s_l_at_1e-4'] / m['s_l_steady']:.2f}"),
    ("sigma^l peak/steady (strain)", lambda m: f"{m['s_l_peak'] / m['s_l_steady']:.2f} "
                                               f"({m['s_l_peak_strain']:.2g})"),
    ("Z_hmin min (strain)", lambda m: f"{m['Zhmin_min']:.2f} ({m['Zhmin_min_strain']:.2g})"),
    ("<h> steady -> end of rest", lambda m: f"{m['h_steady']:.4f} -> {m['h_end_rest']:.4f}"),
    ("sigma/sigma_bar at the end", lambda m: f"{m['s_end_share']:.2f}"),
]


def _monotonic(values, increasing):
    d = np.diff(values)
    return bool(np.all(d > 0) if increasing else np.all(d < 0))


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


def sweep_shapes(figure, ms, est=None):
    """[(shape, measured, paper, shown)] of the criteria of a sweep; ms: {label:
    measurements} of the ensemble means, est: {label: estimates()} (see Sweep).

    Shapes whose cases are not in ms are left out."""
    sweep = Sweep(ms, est)
    checks = {"2a": _hmin_checks, "2b": _mu_checks, "2c": _repulsion_checks,
              "3": _rest_checks}.get(figure, lambda sw: [])
    return shapes(checks(sweep))


def _hmin_checks(sw):
    order = ("1e-2", "3e-3", "1e-3")
    if not sw.have(*order):
        return []
    ps = [sw.peak_strain[k] for k in order]
    real = all(sw.surge[k] for k in order)
    checks = [("hmin_peak_strain", " > ".join(sw.text(k, "s_l_peak_strain", ".2g") for k in order),
               real and ps[0] >= ps[1] >= ps[2] and ps[0] > ps[2]),
              ("hmin_peak_grows", f"{sw.text('1e-2', 's_l_peak_ratio')} -> "
               f"{sw.text('1e-3', 's_l_peak_ratio')} x steady",
               real and sw.peak_ratio["1e-3"] > sw.peak_ratio["1e-2"])]
    if sw.have("3e-4", "1e-4"):
        fine = abs(np.log10(sw.peak_strain["3e-4"] / sw.peak_strain["1e-4"]))
        coarse = abs(np.log10(sw.peak_strain["3e-3"] / sw.peak_strain["1e-3"]))
        checks.append(("hmin_saturates",
                       f"decades moved 3e-4 -> 1e-4: {fine:.2f}, 3e-3 -> 1e-3: {coarse:.2f}",
                       all(sw.surge.values()) and fine < coarse))
    return checks


def _mu_checks(sw):
    if len(sw.ms) < 2:
        return []
    labels = sorted(sw.ms, key=float)
    small = [sw.ms[k]["s_l_at_1e-3"] for k in labels]
    big = [sw.ms[k]["s_bar"] for k in labels]
    spread = max(small) / min(small) if min(small) > 0 else float("inf")
    return [("mu_small_strain", f"max/min {spread:.2f} over mu_p " + ", ".join(labels),
             spread < LIMITS["mu_small_strain"]["spread"]),
            ("mu_large_strain", " < ".join(sw.text(k, "s_bar", ".3g") for k in labels),
             _monotonic(big, True) and big[-1] > LIMITS["mu_large_strain"]["growth"] * big[0])]


def _repulsion_checks(sw):
    if len(sw.ms) < 2:
        return []
    labels = sorted(sw.ms, key=float)
    sbar = [sw.ms[k]["s_bar"] for k in labels]
    checks = [("rep_steady_falls", " > ".join(sw.text(k, "s_bar", ".3g") for k in labels)
               + " (k " + ", ".join(labels) + ")", _monotonic(sbar, False))]
    repulsive = [k for k in labels if float(k) > 0]
    ratios = [sw.ms[k]["rep_ratio"] for k in repulsive]
    if len(ratios) > 1:
        checks.append(("rep_ratio_span", " ... ".join(sw.text(k, "rep_ratio", ".3g")
                                                       for k in (repulsive[0], repulsive[-1])),
                       ratios[-1] / max(ratios[0], 1e-300) >= LIMITS["rep_ratio_span"]["span"]))
    first, last = labels[0], labels[-1]
    checks.append(("rep_peak_lost", f"peak/steady {sw.text(first, 's_l_peak_ratio')} (k {first}) "
                   f"-> {sw.text(last, 's_l_peak_ratio')} (k {last})",
                   sw.peak_ratio[last] < min(LIMITS["rep_peak_lost"]["peak"], sw.peak_ratio[first])))
    return checks


def _rest_checks(sw):
    if not sw.have("full rest", "rest 0.01"):
        return []
    full, ratio_ = sw.ms["full rest"], sw.peak_ratio
    return [paper_check("full_rest_h_grows", sw.est["full rest"],
                        note=f" ({full['h_steady']:.4f} -> {full['h_end_rest']:.4f})"),
            ("full_rest_no_surge", f"peak/steady {sw.text('full rest', 's_l_peak_ratio')}",
             ratio_["full rest"] < LIMITS["full_rest_no_surge"]["peak"]
             or not sw.surge["full rest"]),
            paper_check("short_rest_surge", sw.est["rest 0.01"],
                        also=sw.surge["rest 0.01"] and ratio_["rest 0.01"] > ratio_["full rest"],
                        note=sw.note["rest 0.01"])]


def sweep_report(figure, cases, means, settings, scale, outdir, figure_paths, walls,
                 realisations=None):
    """DIR/report_fig<F>.md: a table of every case and the sweep's section-7 shapes;
    realisations: {key: [tables]} whose spread gives the standard errors."""
    spec = SWEEPS[figure]
    ms = {c["label"]: measurements(means[c["key"]], c["settings"]) for c in cases}
    est = {c["label"]: estimates(realisations[c["key"]], c["settings"])
           for c in cases if realisations and realisations.get(c["key"])}
    lines = [f"# Fig. {figure}: {spec['title']}, scale `{scale}`", "",
             f"N = {settings['N']}, phi = {settings['phi']}, St = {stokes_number(cases[0]['rate']):g}, "
             f"dt = {settings['dt']}, pre-shear strain {settings['pre_strain']}, rest "
             f"{settings['rest_strain']}/gdot unless the case says otherwise, "
             f"{settings['realisations']} realisations per case. " + wall_text(walls), "",
             "| case | parameter set, changed settings | " + " | ".join(h for h, _ in SWEEP_COLUMNS) + " |",
             "| --- | --- |" + " --- |" * len(SWEEP_COLUMNS)]
    for c in cases:
        m = ms[c["label"]]
        changes = "".join(f", {k} {v:g}" for k, v in sorted(c.get("changes", {}).items()))
        lines.append(f"| {c['label']} | `{c['set']}`{changes} | "
                     + " | ".join(f(m) for _, f in SWEEP_COLUMNS) + " |")
    rows = sweep_shapes(figure, ms, est)
    if rows:
        lines += ["", SHOWN_RULE, ""] + shape_table(rows)
    lines += ["", "Figures: " + ", ".join(f"`{os.path.basename(p)}`" for p in figure_paths), ""]
    path = os.path.join(outdir, f"report_fig{figure}.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


