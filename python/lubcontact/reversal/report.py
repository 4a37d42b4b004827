"""The reports in Markdown: DIR/report.md (Fig. 1) and DIR/report_fig<F>.md (the
sweeps), the shapes of docs/physics.rst section 7 as criteria.CRITERIA judges
them on the numbers of measure.measurements() (mean ± standard error over the
realisations, measure.estimates()).
"""

import os
import re

from . import measure
from .accuracy import benchmark_accuracy_text
from .cost import cost_text
from .criteria import CRITERIA, figure1_shapes, sweep_shapes
from .protocol import SWEEPS, stokes_number


def shape_table(rows, why=None):
    """The report's table of [(shape, measured, paper, shown)]; why: {shape: text} of the
    rows not shown, a last column (Fig. 1: fidelity_why())."""
    if why is None:
        return (["| shape (docs/physics.rst, What the paper reports) | measured (mean ± SE) | paper | shown? |",
                 "| --- | --- | --- | --- |"]
                + [f"| {shape} | {measured} | {paper or '-'} | {'yes' if shown else 'no'} |"
                   for shape, measured, paper, shown in rows])
    return (["| shape (docs/physics.rst, What the paper reports) | measured (mean ± SE) | paper | "
             "shown? | why not (docs/fidelity.md) |", "| --- | --- | --- | --- | --- |"]
            + [f"| {shape} | {measured} | {paper or '-'} | {'yes' if shown else 'no'} | "
               f"{'' if shown else why.get(shape, '')} |" for shape, measured, paper, shown in rows])


# docs/fidelity.md, where it says why a Fig. 1 shape differs from the paper: {criterion:
# (the section's heading, one sentence)}; tests/python/test_reversal_package.py checks
# that every Fig. 1 criterion has one and that the headings are the page's.
FIDELITY_PAGE = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))), "docs", "fidelity.md")
_CHOICES = "3. The model's open choices"
_LEGACY = "4. The legacy spin offset and the stock route"
_ROBUST = ("5. Conclusion", "The fidelity page reproduces this shape at its own settings "
           "(conclusion 4), so a no here comes from this run's settings or its noise.")
FIDELITY_WHY = {
    "steady_contact": (_CHOICES, "The contact share stays above the paper's under every open "
                       "choice of the model, nearest to it with no lubrication between "
                       "overlapping spheres."),
    "steady_Zc": (_CHOICES, "Z_c stays above the paper's under every open choice of the model "
                  "and with the paper's own contact threshold, nearest to it with no "
                  "lubrication between overlapping spheres."),
    "steady_P": _ROBUST,
    "steady_open_close": (_CHOICES, "Opening and closing lubrication come out equal only with "
                          "no lubrication between overlapping spheres."),
    "rest_Zc": _ROBUST,
    "rest_fabric": _ROBUST,
    "reversal_resumes": (_LEGACY, "With the model as the paper prints it sigma^l jumps at once "
                         "to a plateau above its steady value; a start near the steady "
                         "magnitude appears only with the spin offset of LAMMPS's "
                         "lubricate/poly, and only at some box sizes."),
    "reversal_surge": (_LEGACY, "No open choice of the model gives a surge; one like the "
                       "paper's, larger and earlier, appears only with the spin offset of "
                       "LAMMPS's lubricate/poly, the code of the paper's time."),
    "reversal_Zhmin": ("1. The paper's statements, one row each", "The minimum of Z_hmin comes "
                       "later than the paper's in every variant, converged in St."),
    "reversal_P_l": _ROBUST,
    "reversal_A_sign": _ROBUST,
    "reversal_recovers": _ROBUST,
    "reversal_minimum": _ROBUST,
    "rate_collapse": _ROBUST,
}


def anchor(heading):
    """The anchor of a Markdown heading as GitHub makes it (lower case, punctuation
    dropped, spaces to hyphens)."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def fidelity_why(outdir, page=FIDELITY_PAGE):
    """{shape: one sentence and a link to its section of docs/fidelity.md} of the Fig. 1
    criteria, the link relative to outdir where the repository's page is there."""
    target = os.path.relpath(page, outdir) if os.path.exists(page) else "docs/fidelity.md"
    target = target.replace(os.sep, "/")
    return {CRITERIA[key].shape: f"{text.rstrip('.')} ([fidelity.md, section "
                                 f"{heading.split('.')[0]}]({target}#{anchor(heading)}))."
            for key, (heading, text) in FIDELITY_WHY.items()}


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


# what the report says of the deck's model (in.reversal's variable model)
STOCK_MODEL_TEXT = (
    "Model `stock`: LAMMPS's own pair styles (hybrid/overlay gran/hooke/history and "
    "lubricate/poly, examples/reversal/model_stock.lmp) with the parameters of `base` "
    "translated, what a LAMMPS user had when the paper was written; not a correct "
    "reference (lubricate/poly is one-sided for unequal spheres, LAMMPS issue 1933, and "
    "offsets the spins under fix deform). It measures s, s_l, s_c, P, P_l, P_c, Z_c and the "
    "spin only: the shapes that need the other columns read nan, and there are no PDF(h) "
    "snapshots.")


def protocol_text(settings):
    """The pre-shear and the rest of a scale's protocol, in words."""
    fast = settings.get("fast_pre_strain", 0.0)
    pre = f"pre-shear strain {settings['pre_strain']}"
    if fast > 0:
        pre += f" (its first {fast:g} at {settings['fast_pre_rate']:g} times the rate)"
    rest = f"rest {settings['rest_strain']}/gdot"
    if settings.get("rest_until_still"):
        rest += f" or until still (still_tol {settings['still_tol']:g} d)"
    return f"{pre}, {rest}"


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
             + f", dt = {settings['dt']}, {protocol_text(settings)}, "
             f"{settings['realisations']} realisations per rate; "
             f"parameters: potentials/ness_sun.lubcontact `base`. " + wall_text(walls), "",
             *([STOCK_MODEL_TEXT, ""] if model == "stock" else []),
             f"Numbers below are for St = {stokes_number(rates[-1]):g}, ± the standard error "
             f"over its {n} realisations. {SHOWN_RULE}", "",
             *shape_table(figure1_shapes(means, settings, realisations), fidelity_why(outdir))]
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
                  f"a pre-shear of {settings['pre_strain']:g} instead of 6, "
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


def sweep_report(figure, cases, means, settings, scale, outdir, figure_paths, walls,
                 realisations=None):
    """DIR/report_fig<F>.md: a table of every case and the sweep's section-7 shapes;
    realisations: {key: [tables]} whose spread gives the standard errors."""
    spec = SWEEPS[figure]
    ms = {c["label"]: measure.measurements(means[c["key"]], c["settings"]) for c in cases}
    est = {c["label"]: measure.estimates(realisations[c["key"]], c["settings"])
           for c in cases if realisations and realisations.get(c["key"])}
    lines = [f"# Fig. {figure}: {spec['title']}, scale `{scale}`", "",
             f"N = {settings['N']}, phi = {settings['phi']}, St = {stokes_number(cases[0]['rate']):g}, "
             f"dt = {settings['dt']}, {protocol_text(settings)} unless the case says otherwise, "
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


