"""The reports: the shapes of physics-notes section 7 measured on the ensemble
means, as DIR/report.md (Fig. 1) and DIR/report_fig<F>.md (the sweeps)."""

import os

import numpy as np

from .. import analysis
from .accuracy import benchmark_accuracy_text
from .cost import cost_text
from .protocol import SWEEPS, stokes_number

def ratio(a, b):
    """a / b, with inf (or nan for 0/0) instead of an error when b is 0."""
    if b == 0:
        return float("nan") if a == 0 else float("inf") * np.sign(a)
    return a / b


SURGE_RISE = 1.2    # a surge's peak over the largest sigma^l before strain 2e-4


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
    m["s_l_peak_strain"], m["s_l_peak"] = analysis.peak(strain, rev["s_l"], lo=2e-4, hi=0.1)
    # a surge is a maximum a good way above every point before the window (the paper's
    # rises by half), not the tail of a decay into it nor a plateau that began earlier
    before = strain < 2e-4
    m["s_l_before_max"] = float(np.max(rev["s_l"][before])) if before.any() else float("nan")
    m["s_l_surge"] = bool(not before.any() or m["s_l_peak"] > SURGE_RISE * m["s_l_before_max"])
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


def figure1_report(means, settings, scale, outdir, figure_paths, walls, snapshots=(), cost=None):
    """DIR/report.md of the Fig. 1 run: the section-7 shapes, snapshots, the cost."""
    rates = sorted(means)
    ms = {rate: measurements(means[rate], settings) for rate in rates}
    m = ms[rates[-1]]
    peak_ratio = m["s_l_peak"] / m["s_l_steady"]
    lines = [f"# Shear reversal, scale `{scale}`", "",
             f"N = {settings['N']}, phi = {settings['phi']}, St = "
             + ", ".join(f"{stokes_number(r):g}" for r in rates)
             + f", dt = {settings['dt']}, pre-shear strain {settings['pre_strain']}, rest "
             f"{settings['rest_strain']}/gdot, {settings['realisations']} realisations per rate; "
             f"parameters: potentials/ness_sun.lubcontact `base`. " + wall_text(walls), "",
             f"Numbers below are for St = {stokes_number(rates[-1]):g} (ensemble mean).", "",
             "| shape (physics-notes section 7) | measured | shown? |", "| --- | --- | --- |"]

    def row(shape, measured, shown):
        lines.append(f"| {shape} | {measured} | {'yes' if shown else 'no'} |")

    row("steady: contact share of shear stress ~0.6 (phi 0.54)", f"{m['contact_share']:.2f}",
        0.4 <= m["contact_share"] <= 0.8)
    row("steady: Z_c ~ 1.5", f"{m['Zc_steady']:.2f}", 0.8 <= m["Zc_steady"] <= 2.5)
    row("steady: P dominated by P^c", f"P^c/P = {m['Pc_share']:.2f}", m["Pc_share"] > 0.5)
    row("steady: sigma^l opening = closing", f"ratio {m['open_close_ratio']:.2f}",
        0.7 <= m["open_close_ratio"] <= 1.4)
    row("rest: Z_c drops to about zero", f"{m['Zc_steady']:.2f} -> {m['Zc_end_rest']:.2f}",
        m["Zc_end_rest"] < 0.3 * m["Zc_steady"])
    row("rest: A_12 and Z_hmin stay", f"A_12 {m['A_xy_steady']:.3f} -> {m['A_xy_end_rest']:.3f}, "
        f"Z_hmin {m['Zhmin_steady']:.2f} -> {m['Zhmin_end_rest']:.2f}",
        abs(m["A_xy_end_rest"] - m["A_xy_steady"]) < 0.3 * abs(m["A_xy_steady"]) + 0.005)
    row("reversal: sigma^l at strain 1e-4 ~ steady", f"{m['s_l_at_1e-4'] / m['s_l_steady']:.2f} x steady",
        0.5 <= m["s_l_at_1e-4"] / m["s_l_steady"] <= 2.0)
    row("reversal: sigma^l surges to a peak ~1.5 x steady near 1e-3 (maximum from 2e-4 to 0.1, "
        f"at least {SURGE_RISE - 1:.0%} above everything before 2e-4)",
        f"{peak_ratio:.2f} x steady at strain {m['s_l_peak_strain']:.2g}"
        + ("" if m["s_l_surge"] else
           f" (against {m['s_l_before_max'] / m['s_l_steady']:.2f} x steady before 2e-4: "
           f"{'a decay' if m['s_l_peak'] < m['s_l_before_max'] else 'a plateau'}, no surge)"),
        peak_ratio > 1.2 and 2e-4 < m["s_l_peak_strain"] <= 3e-2 and m["s_l_surge"])
    row("reversal: Z_hmin minimum near 1e-2", f"{m['Zhmin_min']:.2f} at strain {m['Zhmin_min_strain']:.2g}",
        3e-3 <= m["Zhmin_min_strain"] <= 0.3)
    row("reversal: P^l tensile in that window", f"min P^l/P = {m['P_l_min'] / m['P_bar']:.2f} "
        f"at {m['P_l_min_strain']:.2g}", m["P_l_min"] < 0)
    row("reversal: A_12 changes sign at strain O(1)", f"at {m['A_xy_sign_change_strain']:.2g}",
        0.05 <= m["A_xy_sign_change_strain"] <= 3)
    row("reversal: Z_c and sigma^c recover", f"Z_c {m['Zc_end']:.2f}, sigma^c/sigma_bar "
        f"{m['s_c_end_share']:.2f} at the end", m["Zc_end"] > 0.6 * m["Zc_steady"])
    row("reversal: total stress non-monotonic (minimum)", f"min sigma/sigma_bar = "
        f"{m['s_min'] / m['s_bar']:.2f} at {m['s_min_strain']:.2g}", m["s_min"] < 0.95 * m["s_bar"])
    if len(rates) > 1:
        a, b = (means[r] for r in rates)
        ra, rb = (analysis.reversed_phase(x) for x in (a, b))
        sa = ra["s"] / analysis.steady_mean(a, "s")
        sb = rb["s"] / analysis.steady_mean(b, "s")
        # the two rates have different output points: compare on a's points
        late = ra["strain"] >= 0.1
        sb_on_a = np.interp(ra["strain"], rb["strain"], sb)
        spread = float(np.max(np.abs(sa[late] - sb_on_a[late]))) if late.any() else float("nan")
        row("rate independence: sigma/sigma_bar collapses", f"max difference {spread:.2f} "
            f"for strain >= 0.1 between St {stokes_number(rates[0]):g} and {stokes_number(rates[1]):g}", spread < 0.3)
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
    """[(shape, measured, shown)] of physics-notes section 7 for a sweep; ms: {label: measurements}.

    Shapes whose cases are not in ms are left out."""
    def have(*labels):
        return all(label in ms for label in labels)

    out = []
    peak_ratio = {k: m["s_l_peak"] / m["s_l_steady"] for k, m in ms.items()}
    # a peak that is only the tail of a decay from before strain 2e-4 is no surge
    surge = {k: m.get("s_l_surge", True) for k, m in ms.items()}
    note = {k: "" if surge[k] else " (no surge)" for k in ms}
    peak_strain = {k: m["s_l_peak_strain"] for k, m in ms.items()}
    if figure == "2a" and have("1e-2", "3e-3", "1e-3"):
        ps = [peak_strain[k] for k in ("1e-2", "3e-3", "1e-3")]
        real = all(surge[k] for k in ("1e-2", "3e-3", "1e-3"))
        out.append(("h_min 1e-2 -> 1e-3: the peak strain falls",
                    " > ".join(f"{peak_strain[k]:.2g}{note[k]}" for k in ("1e-2", "3e-3", "1e-3")),
                    real and ps[0] >= ps[1] >= ps[2] and ps[0] > ps[2]))
        out.append(("h_min 1e-2 -> 1e-3: the peak grows",
                    f"{peak_ratio['1e-2']:.2f}{note['1e-2']} -> {peak_ratio['1e-3']:.2f}{note['1e-3']} x steady",
                    real and peak_ratio["1e-3"] > peak_ratio["1e-2"]))
        if have("3e-4", "1e-4"):
            fine = abs(np.log10(peak_strain["3e-4"] / peak_strain["1e-4"]))
            coarse = abs(np.log10(peak_strain["3e-3"] / peak_strain["1e-3"]))
            out.append(("h_min near 1e-4: the peak strain saturates",
                        f"decades moved 3e-4 -> 1e-4: {fine:.2f}, 3e-3 -> 1e-3: {coarse:.2f}",
                        all(surge.values()) and fine < coarse))
    if figure == "2b" and len(ms) > 1:
        labels = sorted(ms, key=float)
        small = [ms[k]["s_l_at_1e-3"] for k in labels]
        big = [ms[k]["s_bar"] for k in labels]
        spread = max(small) / min(small) if min(small) > 0 else float("inf")
        out.append(("mu_p 0 -> 1: small-strain (sigma^l at 1e-3) insensitive",
                    f"max/min {spread:.2f} over mu_p " + ", ".join(labels), spread < 1.5))
        out.append(("mu_p 0 -> 1: large-strain (steady) stress grows strongly",
                    " < ".join(f"{v:.3g}" for v in big),
                    _monotonic(big, True) and big[-1] > 1.5 * big[0]))
    if figure == "2c" and len(ms) > 1:
        labels = sorted(ms, key=float)
        sbar = [ms[k]["s_bar"] for k in labels]
        out.append(("repulsion: steady stress falls as k grows",
                    " > ".join(f"{v:.3g}" for v in sbar) + " (k " + ", ".join(labels) + ")",
                    _monotonic(sbar, False)))
        ratios = [ms[k]["rep_ratio"] for k in labels if float(k) > 0]
        if len(ratios) > 1:
            out.append(("repulsion: sigma^r/sigma^c spans about two decades",
                        " ... ".join(f"{v:.3g}" for v in (ratios[0], ratios[-1])),
                        ratios[-1] / max(ratios[0], 1e-300) >= 30))
        out.append(("repulsion: the microfragile sigma^l peak is lost as k grows",
                    f"peak/steady {peak_ratio[labels[0]]:.2f} (k {labels[0]}) -> "
                    f"{peak_ratio[labels[-1]]:.2f} (k {labels[-1]})",
                    peak_ratio[labels[-1]] < min(1.2, peak_ratio[labels[0]])))
    if figure == "3" and have("full rest", "rest 0.01"):
        full = ms["full rest"]
        out.append(("large k, full rest: <h> grows during the rest",
                    f"{full['h_steady']:.4f} -> {full['h_end_rest']:.4f}",
                    full["h_end_rest"] > 1.05 * full["h_steady"]))
        out.append(("large k, full rest: no sigma^l surge",
                    f"peak/steady {peak_ratio['full rest']:.2f}{note['full rest']}",
                    peak_ratio["full rest"] < 1.2 or not surge["full rest"]))
        out.append(("large k, rest 0.01: the sigma^l surge comes back (about +100 %)",
                    f"peak/steady {peak_ratio['rest 0.01']:.2f}{note['rest 0.01']}",
                    surge["rest 0.01"] and peak_ratio["rest 0.01"] > 1.5
                    and peak_ratio["rest 0.01"] > peak_ratio["full rest"]))
    return out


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
    shapes = sweep_shapes(figure, ms)
    if shapes:
        lines += ["", "| shape (physics-notes section 7) | measured | shown? |", "| --- | --- | --- |"]
        lines += [f"| {shape} | {measured} | {'yes' if shown else 'no'} |" for shape, measured, shown in shapes]
    lines += ["", "Figures: " + ", ".join(f"`{os.path.basename(p)}`" for p in figure_paths), ""]
    path = os.path.join(outdir, f"report_fig{figure}.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


