"""The reports: the shapes of physics-notes section 7 measured on the ensemble
means, as DIR/report.md (Fig. 1) and DIR/report_fig<F>.md (the sweeps).

What a run must show to reproduce the paper is the table CRITERIA below, one
entry per shape with its thresholds and the statement of the physics notes it
tests (physics-notes.md of the project's design notes, shared/design/ beside
the repository; "7 Reversal" is the item "Reversal" of its section 7).
"""

import os
from typing import NamedTuple

import numpy as np

from .. import analysis
from .accuracy import benchmark_accuracy_text
from .cost import cost_text
from .protocol import SWEEPS, stokes_number


class Criterion(NamedTuple):
    shape: str      # the reports' wording
    limits: dict    # the thresholds that decide whether a run shows it
    notes: str      # the physics-notes statement it tests


# A sigma^l surge after reversal: a maximum over the strains of window, above
# everything before the window by more than `above` and above steady by `peak` x
# (the wording of "reversal_surge" states these numbers).
SURGE = dict(window=(2e-4, 0.1), above=0.2, peak=1.2)

CRITERIA = {
    # Fig. 1, on the ensemble mean of the scale's fastest rate
    "steady_contact": Criterion(
        "steady: contact share of shear stress ~0.6 (phi 0.54)", dict(lo=0.4, hi=0.8),
        "7 Steady state: contact stress is the larger part of the shear stress (about 60 % "
        "at phi 0.54)"),
    "steady_Zc": Criterion("steady: Z_c ~ 1.5", dict(lo=0.8, hi=2.5),
                           "7 Steady state: Z_c about 1.5"),
    "steady_P": Criterion("steady: P dominated by P^c", dict(contact_share=0.5),
                          "7 Steady state: P dominated by its contact part"),
    "steady_open_close": Criterion("steady: sigma^l opening = closing", dict(lo=0.7, hi=1.4),
                                   "7 Steady state: sigma^l_opening equals sigma^l_closing"),
    "rest_Zc": Criterion("rest: Z_c drops to about zero", dict(of_steady=0.3),
                         "7 Cessation: Z_c drops to about zero"),
    "rest_fabric": Criterion("rest: A_12 and Z_hmin stay", dict(of_steady=0.3, slack=0.005),
                             "7 Cessation: A_12 and Z_hmin stay constant"),
    "reversal_resumes": Criterion(
        "reversal: sigma^l at strain 1e-4 ~ steady", dict(lo=0.5, hi=2.0),
        "7 Reversal: sigma^l resumes its steady magnitude for strains <= 1e-4"),
    "reversal_surge": Criterion(
        "reversal: sigma^l surges to a peak ~1.5 x steady near 1e-3 (maximum from 2e-4 to 0.1, "
        "at least 20% above everything before 2e-4)",
        dict(SURGE, latest=3e-2),
        "7 Reversal: then surges to a peak about 50 % above it near strain 1e-3"),
    "reversal_Zhmin": Criterion("reversal: Z_hmin minimum near 1e-2", dict(lo=3e-3, hi=0.3),
                                "7 Reversal: Z_hmin falls to a minimum near 1e-2"),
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
        "large k, full rest: <h> grows during the rest", dict(growth=1.05),
        "7 Repulsion: the microfragile peak is lost (the paper's Fig. 3(a): <h> grows from "
        "about 0.06 d to 0.08 d during the rest)"),
    "full_rest_no_surge": Criterion("large k, full rest: no sigma^l surge",
                                    dict(peak=SURGE["peak"]),
                                    "7 Repulsion: the microfragile peak is lost"),
    "short_rest_surge": Criterion(
        "large k, rest 0.01: the sigma^l surge comes back (about +100 %)", dict(peak=1.5),
        "7 Repulsion: it comes back (about +100 % in sigma^l) after a very short rest "
        "(strain 0.01)"),
}
LIMITS = {name: c.limits for name, c in CRITERIA.items()}


def within(value, limits):
    return limits["lo"] <= value <= limits["hi"]


def shapes(checks):
    """[(shape, measured, shown)] of [(criterion name, measured, shown)]."""
    return [(CRITERIA[name].shape, measured, shown) for name, measured, shown in checks]


def shape_table(rows):
    """The report's table of [(shape, measured, shown)]."""
    return (["| shape (physics-notes section 7) | measured | shown? |", "| --- | --- | --- |"]
            + [f"| {shape} | {measured} | {'yes' if shown else 'no'} |"
               for shape, measured, shown in rows])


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
    return m


def wall_text(walls):
    if walls is None:
        return ("Wall time of the runs: not measured here (redrawn with --no-run from the "
                "output of an earlier run).")
    return f"Wall time of the runs started by this invocation: {walls:.0f} s."


def figure1_shapes(means, settings):
    """[(shape, measured, shown)] of the Fig. 1 criteria; means: {rate: ensemble mean}."""
    rates = sorted(means)
    m = measurements(means[rates[-1]], settings)
    peak_ratio = m["s_l_peak"] / m["s_l_steady"]
    surge = LIMITS["reversal_surge"]
    checks = [
        ("steady_contact", f"{m['contact_share']:.2f}",
         within(m["contact_share"], LIMITS["steady_contact"])),
        ("steady_Zc", f"{m['Zc_steady']:.2f}", within(m["Zc_steady"], LIMITS["steady_Zc"])),
        ("steady_P", f"P^c/P = {m['Pc_share']:.2f}",
         m["Pc_share"] > LIMITS["steady_P"]["contact_share"]),
        ("steady_open_close", f"ratio {m['open_close_ratio']:.2f}",
         within(m["open_close_ratio"], LIMITS["steady_open_close"])),
        ("rest_Zc", f"{m['Zc_steady']:.2f} -> {m['Zc_end_rest']:.2f}",
         m["Zc_end_rest"] < LIMITS["rest_Zc"]["of_steady"] * m["Zc_steady"]),
        ("rest_fabric", f"A_12 {m['A_xy_steady']:.3f} -> {m['A_xy_end_rest']:.3f}, "
         f"Z_hmin {m['Zhmin_steady']:.2f} -> {m['Zhmin_end_rest']:.2f}",
         abs(m["A_xy_end_rest"] - m["A_xy_steady"])
         < LIMITS["rest_fabric"]["of_steady"] * abs(m["A_xy_steady"]) + LIMITS["rest_fabric"]["slack"]),
        ("reversal_resumes", f"{m['s_l_at_1e-4'] / m['s_l_steady']:.2f} x steady",
         within(m["s_l_at_1e-4"] / m["s_l_steady"], LIMITS["reversal_resumes"])),
        ("reversal_surge", f"{peak_ratio:.2f} x steady at strain {m['s_l_peak_strain']:.2g}"
         + ("" if m["s_l_surge"] else
            f" (against {m['s_l_before_max'] / m['s_l_steady']:.2f} x steady before 2e-4: "
            f"{'a decay' if m['s_l_peak'] < m['s_l_before_max'] else 'a plateau'}, no surge)"),
         peak_ratio > surge["peak"] and surge["window"][0] < m["s_l_peak_strain"] <= surge["latest"]
         and m["s_l_surge"]),
        ("reversal_Zhmin", f"{m['Zhmin_min']:.2f} at strain {m['Zhmin_min_strain']:.2g}",
         within(m["Zhmin_min_strain"], LIMITS["reversal_Zhmin"])),
        ("reversal_P_l", f"min P^l/P = {m['P_l_min'] / m['P_bar']:.2f} at {m['P_l_min_strain']:.2g}",
         m["P_l_min"] < LIMITS["reversal_P_l"]["below"]),
        ("reversal_A_sign", f"at {m['A_xy_sign_change_strain']:.2g}",
         within(m["A_xy_sign_change_strain"], LIMITS["reversal_A_sign"])),
        ("reversal_recovers", f"Z_c {m['Zc_end']:.2f}, sigma^c/sigma_bar {m['s_c_end_share']:.2f} "
         "at the end", m["Zc_end"] > LIMITS["reversal_recovers"]["of_steady"] * m["Zc_steady"]),
        ("reversal_minimum", f"min sigma/sigma_bar = {m['s_min'] / m['s_bar']:.2f} at "
         f"{m['s_min_strain']:.2g}", m["s_min"] < LIMITS["reversal_minimum"]["of_steady"] * m["s_bar"]),
    ]
    if len(rates) > 1:
        collapse = LIMITS["rate_collapse"]
        a, b = (means[r] for r in rates)
        ra, rb = (analysis.reversed_phase(x) for x in (a, b))
        sa = ra["s"] / analysis.steady_mean(a, "s")
        sb = rb["s"] / analysis.steady_mean(b, "s")
        # the two rates have different output points: compare on a's points
        late = ra["strain"] >= collapse["from_strain"]
        sb_on_a = np.interp(ra["strain"], rb["strain"], sb)
        spread = float(np.max(np.abs(sa[late] - sb_on_a[late]))) if late.any() else float("nan")
        checks.append(("rate_collapse", f"max difference {spread:.2f} for strain >= "
                       f"{collapse['from_strain']:g} between St {stokes_number(rates[0]):g} and "
                       f"{stokes_number(rates[1]):g}", spread < collapse["difference"]))
    return shapes(checks)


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
                   model=None):
    """DIR/report.md of the Fig. 1 run: the section-7 shapes, snapshots, the cost.

    model: in.reversal's model if given to the deck (None: lubcontact)."""
    rates = sorted(means)
    lines = [f"# Shear reversal, scale `{scale}`", "",
             f"N = {settings['N']}, phi = {settings['phi']}, St = "
             + ", ".join(f"{stokes_number(r):g}" for r in rates)
             + f", dt = {settings['dt']}, pre-shear strain {settings['pre_strain']}, rest "
             f"{settings['rest_strain']}/gdot, {settings['realisations']} realisations per rate; "
             f"parameters: potentials/ness_sun.lubcontact `base`. " + wall_text(walls), "",
             *([STOCK_MODEL_TEXT, ""] if model == "stock" else []),
             f"Numbers below are for St = {stokes_number(rates[-1]):g} (ensemble mean).", "",
             *shape_table(figure1_shapes(means, settings))]
    lines += ["", "Figures: " + ", ".join(f"`{os.path.basename(p)}`" for p in figure_paths), ""]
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


def sweep_shapes(figure, ms):
    """[(shape, measured, shown)] of the criteria of a sweep; ms: {label: measurements}.

    Shapes whose cases are not in ms are left out."""
    def have(*labels):
        return all(label in ms for label in labels)

    checks = []
    peak_ratio = {k: m["s_l_peak"] / m["s_l_steady"] for k, m in ms.items()}
    # a peak that is only the tail of a decay from before strain 2e-4 is no surge
    surge = {k: m.get("s_l_surge", True) for k, m in ms.items()}
    note = {k: "" if surge[k] else " (no surge)" for k in ms}
    peak_strain = {k: m["s_l_peak_strain"] for k, m in ms.items()}
    if figure == "2a" and have("1e-2", "3e-3", "1e-3"):
        ps = [peak_strain[k] for k in ("1e-2", "3e-3", "1e-3")]
        real = all(surge[k] for k in ("1e-2", "3e-3", "1e-3"))
        checks.append(("hmin_peak_strain",
                       " > ".join(f"{peak_strain[k]:.2g}{note[k]}" for k in ("1e-2", "3e-3", "1e-3")),
                       real and ps[0] >= ps[1] >= ps[2] and ps[0] > ps[2]))
        checks.append(("hmin_peak_grows",
                       f"{peak_ratio['1e-2']:.2f}{note['1e-2']} -> {peak_ratio['1e-3']:.2f}"
                       f"{note['1e-3']} x steady",
                       real and peak_ratio["1e-3"] > peak_ratio["1e-2"]))
        if have("3e-4", "1e-4"):
            fine = abs(np.log10(peak_strain["3e-4"] / peak_strain["1e-4"]))
            coarse = abs(np.log10(peak_strain["3e-3"] / peak_strain["1e-3"]))
            checks.append(("hmin_saturates",
                           f"decades moved 3e-4 -> 1e-4: {fine:.2f}, 3e-3 -> 1e-3: {coarse:.2f}",
                           all(surge.values()) and fine < coarse))
    if figure == "2b" and len(ms) > 1:
        labels = sorted(ms, key=float)
        small = [ms[k]["s_l_at_1e-3"] for k in labels]
        big = [ms[k]["s_bar"] for k in labels]
        spread = max(small) / min(small) if min(small) > 0 else float("inf")
        checks.append(("mu_small_strain", f"max/min {spread:.2f} over mu_p " + ", ".join(labels),
                       spread < LIMITS["mu_small_strain"]["spread"]))
        checks.append(("mu_large_strain", " < ".join(f"{v:.3g}" for v in big),
                       _monotonic(big, True)
                       and big[-1] > LIMITS["mu_large_strain"]["growth"] * big[0]))
    if figure == "2c" and len(ms) > 1:
        labels = sorted(ms, key=float)
        sbar = [ms[k]["s_bar"] for k in labels]
        checks.append(("rep_steady_falls",
                       " > ".join(f"{v:.3g}" for v in sbar) + " (k " + ", ".join(labels) + ")",
                       _monotonic(sbar, False)))
        ratios = [ms[k]["rep_ratio"] for k in labels if float(k) > 0]
        if len(ratios) > 1:
            checks.append(("rep_ratio_span", " ... ".join(f"{v:.3g}" for v in (ratios[0], ratios[-1])),
                           ratios[-1] / max(ratios[0], 1e-300) >= LIMITS["rep_ratio_span"]["span"]))
        checks.append(("rep_peak_lost",
                       f"peak/steady {peak_ratio[labels[0]]:.2f} (k {labels[0]}) -> "
                       f"{peak_ratio[labels[-1]]:.2f} (k {labels[-1]})",
                       peak_ratio[labels[-1]] < min(LIMITS["rep_peak_lost"]["peak"],
                                                    peak_ratio[labels[0]])))
    if figure == "3" and have("full rest", "rest 0.01"):
        full = ms["full rest"]
        checks.append(("full_rest_h_grows", f"{full['h_steady']:.4f} -> {full['h_end_rest']:.4f}",
                       full["h_end_rest"] > LIMITS["full_rest_h_grows"]["growth"] * full["h_steady"]))
        checks.append(("full_rest_no_surge",
                       f"peak/steady {peak_ratio['full rest']:.2f}{note['full rest']}",
                       peak_ratio["full rest"] < LIMITS["full_rest_no_surge"]["peak"]
                       or not surge["full rest"]))
        checks.append(("short_rest_surge",
                       f"peak/steady {peak_ratio['rest 0.01']:.2f}{note['rest 0.01']}",
                       surge["rest 0.01"] and peak_ratio["rest 0.01"] > LIMITS["short_rest_surge"]["peak"]
                       and peak_ratio["rest 0.01"] > peak_ratio["full rest"]))
    return shapes(checks)


def sweep_report(figure, cases, means, settings, scale, outdir, figure_paths, walls):
    """DIR/report_fig<F>.md: a table of every case and the sweep's section-7 shapes."""
    spec = SWEEPS[figure]
    ms = {c["label"]: measurements(means[c["key"]], c["settings"]) for c in cases}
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
    rows = sweep_shapes(figure, ms)
    if rows:
        lines += [""] + shape_table(rows)
    lines += ["", "Figures: " + ", ".join(f"`{os.path.basename(p)}`" for p in figure_paths), ""]
    path = os.path.join(outdir, f"report_fig{figure}.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


