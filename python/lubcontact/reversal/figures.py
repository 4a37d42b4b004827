"""The figures as tables, and the one function that draws them.

A panel is (file name, [axes]); an axes is a dict:
  x: "t" (the paper's gdot t: reversal at 0) or "rev" (strain after reversal, log axis)
  lines, twin: [(source, column, norm, label, style)] on the left / a right-hand axis;
    source: a key of the sources, or "each" for one line per source of the order list
    ({name} in the label is then the source's label); norm: the column whose steady
    value scales the line, a (source, column) pair, or None for the raw values
  kind "pdf": the PDF(h) snapshots of source src instead of lines;
  letter: the panel's letter as the paper's figure names it, e.g. "(a) inset"
    (default: (a), (b), ... in the order of the file's axes); title: optional.

How they are drawn (draw()): every column has one colour in every panel
(COLOURS: a contribution's sigma and P share it, P dashed), except in a panel
whose lines are all "each" lines, where the colour is the source's (one per
case of a sweep, in the order list; VARIANT_COLOURS); an "each" line among
other columns keeps its column's colour and takes a line style per source
(the last of the order, the base case, solid).  A source's realisations
(runs: their tables) give each line a band of mean ± standard error when
there are two or more.  A_c,12 is not a number where there is no contact
(MASKED: drawn as a gap).  PDF(h) is drawn on log axes (log density, and a
symmetric log h that keeps the contacts, h < 0); the legends are put below
the axes, off the curves.
"""

import os
import warnings

import numpy as np

from .. import analysis
from .protocol import SWEEPS

STRESS = [("base", "s", "s", "sigma", "-"), ("base", "s_c", "s", "sigma^c", "-"),
          ("base", "s_l", "s", "sigma^l", "-")]
FIG1_PANELS = [
    ("fig1a_stress.png", [
        dict(x="t", ylabel="stress / steady total", letter="(a)",
             lines=[("each", "s", "s", "sigma, {name}", "-")]
             + STRESS[1:] + [("base", "P", "P", "P", "--"), ("base", "P_c", "P", "P^c", "--"),
                             ("base", "P_l", "P", "P^l", "--")]),
        dict(x="rev", ylabel="stress / steady total", letter="(a) inset",
             lines=STRESS + [("base", "P_l", "P", "P^l", "--")])]),
    ("fig1b_lubrication.png", [
        dict(x="rev", ylabel="stress / steady total", letter="(b)",
             lines=[("base", c, "s", f"sigma^l {n}", "-") for c, n in
                    (("s_ln", "normal"), ("s_lt", "tangential"), ("s_lo", "opening"), ("s_lc", "closing"))]),
        dict(x="rev", ylabel="scaled by steady value", letter="(b) inset",
             lines=[("base", "h", "h", "<h>/<h> steady", "-"), ("base", "Vn", "Vn", "<V_n>/<V_n> steady", "-"),
                    ("base", "Vt", "Vn", "<V_t>/<V_n> steady", "-")])]),
    ("fig1c_microstructure.png", [
        dict(x="t", ylabel="Z_c", letter="(c)", lines=[("base", "Zc", None, "Z_c", "-")],
             twin=[("base", "A_xy", None, "A_12", "-")], twin_ylabel="A_12"),
        dict(x="rev", ylabel="coordination", letter="(c) inset",
             lines=[("base", "Zc", None, "Z_c", "-"), ("base", "Zhmin", None, "Z_hmin", "-")])]),
    ("figA1_Z_Ac.png", [
        dict(x="t", ylabel="Z (h < h_max)", lines=[("base", "Z", None, "Z", "-")],
             twin=[("base", "Ac_xy", None, "A_c,12", "-")], twin_ylabel="A_c,12"),
        dict(x="rev", ylabel="Z (h < h_max)", lines=[("base", "Z", None, "Z", "-")],
             twin=[("base", "Ac_xy", None, "A_c,12", "-")], twin_ylabel="A_c,12")]),
    ("figA2a_pdf_h.png", [dict(kind="pdf", src="base", letter="(a)")]),
]


def fig3_panels(keys):
    """Fig. 3 (a) and (b), one row per case, and the PDF(h) appendix of both."""
    axes = []
    for key, letter in zip(keys, letters()):
        lines = [(key, c, "s", label, "-") for c, label in
                 (("s", "sigma"), ("s_c", "sigma^c"), ("s_l", "sigma^l"), ("s_r", "sigma^r"))]
        axes += [dict(x="t", ylabel="stress / steady total", title=key, letter=letter,
                      lines=lines),
                 dict(x="rev", ylabel="stress / steady total", letter=f"{letter} right inset",
                      lines=lines),
                 dict(x="rev", ylabel="<h> / d", letter=f"{letter} middle inset",
                      lines=[(key, "h", None, "<h>", "-")],
                      twin=[(key, "Zhmin", None, "Z_hmin", "-")], twin_ylabel="Z_hmin")]
    return [("fig3_stabilised.png", axes),
            ("figA2b_pdf_h.png", [dict(kind="pdf", src=key, title=key, letter="(b)")
                                  for key in keys])]


def sweep_panels(figure, keys):
    """Fig. 2(a), (b) or (c): the sweep's column of every case, against gdot t and strain."""
    spec = SWEEPS[figure]
    norm = "s" if spec["norm"] == "own" else ("base", "s")
    lines = [("each", spec["column"], norm, "{name}", "-")]
    scale = "own" if spec["norm"] == "own" else "the base case's"
    ylabel = f"{dict(s='sigma', s_l='sigma^l')[spec['column']]} / {scale} steady sigma"
    # the paper draws 2(a) against log strain, 2(b) and 2(c) against gdot t; the other
    # axis is the primed panel
    letter = f"({figure[1:]})"
    first, second = (f"{letter}'", letter) if spec["xlog"] else (letter, f"{letter}'")
    return [(f"fig{figure}_{spec['name']}.png",
             [dict(x="t", ylabel=ylabel, title=spec["title"], letter=first, lines=lines),
              dict(x="rev", ylabel=ylabel, letter=second, lines=lines)])]


# One colour per column in every panel (a contribution's sigma and P share theirs,
# P dashed in the tables); the colours of the sources of a panel of "each" lines.
COLOURS = {"s": "tab:blue", "P": "tab:blue", "s_c": "tab:orange", "P_c": "tab:orange",
           "s_l": "tab:green", "P_l": "tab:green", "s_r": "tab:red", "P_r": "tab:red",
           "s_ln": "tab:purple", "s_lt": "tab:brown", "s_lo": "tab:pink", "s_lc": "tab:olive",
           "Vn": "tab:purple", "Vt": "tab:brown", "h": "goldenrod",
           "Zc": "black", "Zhmin": "tab:cyan", "Z": "tab:gray", "A_xy": "crimson",
           "Ac_xy": "crimson"}
VARIANT_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple",
                   "tab:brown", "tab:pink", "tab:olive", "tab:cyan"]
# line styles of an "each" line among other columns: the last source of the order
# (Fig. 1: the fastest rate, the base case) solid
VARIANT_STYLES = ["-", ":", "-.", (0, (5, 1)), (0, (1, 3))]
# columns that are not a number where a count column is zero: the mechanical fabric
# A_c,12 of no contacts (compute lubcontact/micro writes 0 there)
MASKED = {"Ac_xy": "Zc"}
# the PDF(h) snapshots in one colour each
MOMENT_COLOURS = {"steady": "tab:blue", "rest": "tab:orange", "reversed": "tab:green"}
PDF_LINEAR = 1e-3    # the PDF(h) axis is linear within this of h = 0 (the bin width)


def letters():
    """(a), (b), ... (z)."""
    return [f"({chr(ord('a') + k)})" for k in range(26)]


def masked_column(table, column):
    """A column as floats, nan where its MASKED count column is zero."""
    y = np.asarray(table[column], dtype=float)
    if column in MASKED and MASKED[column] in table:
        y = np.where(np.asarray(table[MASKED[column]], dtype=float) > 0, y, np.nan)
    return y


def ensemble_column(source, column):
    """(mean, standard error or None) of a column of a source: over its realisations
    (runs) when it has two or more, weighting a MASKED column by its count (so that
    realisations without contacts do not count and none gives nan); else the table's."""
    runs = source.get("runs") or []
    if len(runs) < 2:
        return masked_column(source["table"], column), None
    values = np.array([np.asarray(t[column], dtype=float) for t in runs])
    if column in MASKED and all(MASKED[column] in t for t in runs):
        weights = np.array([np.asarray(t[MASKED[column]], dtype=float) for t in runs])
        total, count = weights.sum(axis=0), (weights > 0).sum(axis=0)
        values = np.where(weights > 0, values, np.nan)
        with warnings.catch_warnings(), np.errstate(invalid="ignore", divide="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)    # no or one realisation
            mean = np.where(total > 0, np.nansum(weights * values, axis=0) / total, np.nan)
            se = np.where(count > 1, np.nanstd(values, axis=0, ddof=1) / np.sqrt(count), np.nan)
        return mean, se
    return values.mean(axis=0), values.std(axis=0, ddof=1) / np.sqrt(len(runs))


def line_bands(sources, order, x, line):
    """[(label, x values, y values, standard error or None)] that one line spec of a
    panel table draws (see line_data)."""
    src, column, norm, label, _ = line
    out = []
    for key in (order if src == "each" else [src]):
        table, settings = sources[key]["table"], sources[key]["settings"]
        y, se = ensemble_column(sources[key], column)
        if norm is not None:
            nsrc, ncol = norm if isinstance(norm, tuple) else (key, norm)
            scale = analysis.steady_mean(sources[nsrc]["table"], ncol)
            y = y / scale
            se = None if se is None else se / abs(scale)
        name = label.format(name=sources[key]["label"])
        if x == "t":
            out.append((name, analysis.paper_time(table, settings["pre_strain"],
                                                  settings["rest_strain"]), y, se))
        else:
            rev = table["phase"] == analysis.PHASE_REVERSED
            out.append((name, np.asarray(table["strain"])[rev], y[rev],
                        None if se is None else se[rev]))
    return out


def line_data(sources, order, x, line):
    """[(label, x values, y values)] that one line spec of a panel table draws."""
    return [(label, xs, ys) for label, xs, ys, _ in line_bands(sources, order, x, line)]


def line_styles(spec, line, order):
    """[(colour, line style)] of the lines one line spec of an axes draws (see the
    module's docstring): by source in a panel of "each" lines only, else by column."""
    src, column, _, _, style = line
    keys = order if src == "each" else [src]
    specs = spec.get("lines", []) + spec.get("twin", [])
    if all(ln[0] == "each" for ln in specs):
        return [(VARIANT_COLOURS[order.index(k) % len(VARIANT_COLOURS)], style) for k in keys]
    colour = COLOURS.get(column, "tab:gray")
    if src != "each":
        return [(colour, style)]
    n = len(order)
    return [(colour, VARIANT_STYLES[(n - 1 - order.index(k)) % len(VARIANT_STYLES)])
            for k in keys]


def plot_lines(ax, spec, line, sources, order):
    """Draw one line spec into ax, with its SE band where there is one."""
    x = spec["x"]
    for (label, xs, ys, se), (colour, style) in zip(line_bands(sources, order, x, line),
                                                    line_styles(spec, line, order)):
        ax.plot(xs, ys, ls=style, lw=1, color=colour, label=label)
        if se is not None:
            ax.fill_between(xs, ys - se, ys + se, color=colour, alpha=0.2, lw=0)
    if x == "rev":
        ax.set_xscale("log")


def plot_pdf(ax, spec, sources):
    """The PDF(h) snapshots of a source on log axes: log density, and h / d on a
    symmetric log axis, linear within PDF_LINEAR of 0 (the contacts, h <= 0, left of the
    line at 0) and logarithmic beyond, where the gaps span decades."""
    lowest = np.inf
    for moment, curve in sources[spec["src"]].get("pdf", {}).items():
        centres, pdf = np.asarray(curve[0], dtype=float), np.asarray(curve[1], dtype=float)
        se = curve[2] if len(curve) > 2 else None
        y = np.where(pdf > 0, pdf, np.nan)                # empty bins: gaps, not log(0)
        lowest = min(lowest, np.nanmin(y, initial=np.inf))
        line, = ax.plot(centres, y, marker=".", ms=3, lw=1, color=MOMENT_COLOURS.get(moment),
                        label=moment)
        if se is not None:
            se = np.asarray(se, dtype=float)
            lo = np.where(pdf - se > 0, pdf - se, np.nan)
            ax.fill_between(centres, lo, y + se, color=line.get_color(), alpha=0.2, lw=0)
    ax.set_xscale("symlog", linthresh=PDF_LINEAR, linscale=0.5)
    ax.set_yscale("log")
    if np.isfinite(lowest):      # the curves, not a band's lower edge near 0, set the range
        ax.set_ylim(bottom=lowest / 2)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel(f"h / d (linear within {PDF_LINEAR:g}, contacts h < 0 left of 0)")
    ax.set_ylabel("PDF(h)")


def legend_below(ax, handles, labels):
    """One legend for an axes and its twin, below the axes (off the curves)."""
    if handles:
        ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.16),
                  ncol=min(4, len(handles)), fontsize=7, frameon=False)


def make_figure(axes_specs, sources, order):
    """The matplotlib figure of one panel (its axes specs); the caller closes it."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ncol = min(len(axes_specs), 3)
    nrow = (len(axes_specs) + ncol - 1) // ncol
    fig, axs = plt.subplots(nrow, ncol, figsize=(5 * ncol, 4.3 * nrow), squeeze=False,
                            layout="constrained")
    for ax, spec, letter in zip(axs.flat, axes_specs, letters()):
        handles, labels = [], []
        if spec.get("kind") == "pdf":
            plot_pdf(ax, spec, sources)
        else:
            for line in spec["lines"]:
                plot_lines(ax, spec, line, sources, order)
            ax.set_xlabel("gdot t" if spec["x"] == "t" else "strain after reversal")
            ax.set_ylabel(spec.get("ylabel", ""))
            if spec["x"] == "t":
                ax.axvline(0, color="k", lw=0.5)
            if spec.get("twin"):
                tw = ax.twinx()
                for line in spec["twin"]:
                    plot_lines(tw, spec, line, sources, order)
                tw.set_ylabel(spec.get("twin_ylabel", ""))
                handles, labels = tw.get_legend_handles_labels()
        h, lab = ax.get_legend_handles_labels()
        legend_below(ax, h + handles, lab + labels)
        ax.set_title(spec.get("letter", letter), loc="left", fontsize=10, fontweight="bold")
        if spec.get("title"):
            ax.set_title(spec["title"], fontsize=9)
    for ax in list(axs.flat)[len(axes_specs):]:
        ax.set_visible(False)
    return fig


def draw(panels, sources, order, outdir):
    """Draw table-driven panels (see FIG1_PANELS); returns the PNG paths.

    sources: {key: dict(table=mean, settings=..., label=..., runs=[the realisations'
    tables] (optional: the SE bands), pdf={moment: (centres, pdf[, se])})},
    order: the keys that "each" runs over."""
    import matplotlib.pyplot as plt
    paths = []
    for name, axes_specs in panels:
        fig = make_figure(axes_specs, sources, order)
        path = os.path.join(outdir, name)
        fig.savefig(path, dpi=90)
        plt.close(fig)
        paths.append(path)
    return paths


def mean_pdf(case_dir, label, seeds):
    """(centres, mean PDF(h), its standard error or None) of the snapshot label over
    the seeds of a case (the SE from two seeds on)."""
    curves = [analysis.pdf_table(os.path.join(case_dir, f"pdf_r{seed}_{label}.dat"))
              for seed in seeds]
    values = np.array([c[1] for c in curves])
    se = values.std(axis=0, ddof=1) / np.sqrt(len(curves)) if len(curves) > 1 else None
    return curves[0][0], values.mean(axis=0), se


def case_pdfs(case_dir, seeds):
    """{moment: (centres, mean PDF(h), SE)} of a case, for a "pdf" panel: the moments whose
    snapshots every seed wrote (model stock writes none; its panel stays empty)."""
    return {label: mean_pdf(case_dir, label, seeds) for label in ("steady", "rest", "reversed")
            if all(os.path.exists(os.path.join(case_dir, f"pdf_r{seed}_{label}.dat"))
                   for seed in seeds)}


# the dump-image snapshots of realisation 1 (in.reversal's image_prefix)
SNAPSHOT_MOMENTS = (("steady", "steady state (end of the pre-shear)"), ("rest", "end of the rest"),
                    ("reversed", "just after reversal (strain 1e-2)"))
SNAPSHOT_DECK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "examples",
                             "reversal", "snapshot.lmp")
SNAPSHOT_KEY = "colour key of the snapshots: touching neighbours per sphere"


def snapshot_colours(deck=SNAPSHOT_DECK):
    """(lo, hi, [(value, colour name)]) of the colour map the snapshots are drawn with:
    the amap of the deck's write_dump image (continuous, min and max as lo and hi)."""
    with open(deck) as f:
        words = f.read().split("amap", 1)[1].split()
    lo, hi, style, n = float(words[0]), float(words[1]), words[2], int(words[4])
    if not style.startswith("c"):
        raise ValueError(f"{deck}: amap style {style}; the key draws continuous maps only")
    nodes = []
    for k in range(n):
        value, colour = words[5 + 2 * k], words[6 + 2 * k].strip('"')
        nodes.append((lo if value == "min" else hi if value == "max" else float(value), colour))
    return lo, hi, nodes


def snapshot_key(path, deck=SNAPSHOT_DECK):
    """Draw the snapshots' colour key (a colour bar of the deck's amap) into path."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LinearSegmentedColormap, Normalize

    lo, hi, nodes = snapshot_colours(deck)
    cmap = LinearSegmentedColormap.from_list(
        "snapshot", [((v - lo) / (hi - lo), c) for v, c in nodes])
    fig, ax = plt.subplots(figsize=(4.5, 0.9), layout="constrained")
    bar = fig.colorbar(matplotlib.cm.ScalarMappable(Normalize(lo, hi), cmap), cax=ax,
                       orientation="horizontal")
    ticks = np.arange(np.ceil(lo), np.floor(hi) + 1)
    bar.set_ticks(ticks, labels=[f"{t:g}" + (" or more" if t == hi else "") for t in ticks])
    bar.set_label("touching neighbours per sphere (compute contact/atom)", fontsize=8)
    ax.tick_params(labelsize=8)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def snapshots(outdir, prefix="snapshot"):
    """[(path, moment)] of the snapshots that exist in outdir, and when there are any,
    their colour key (drawn as outdir/<prefix>_key.png, SNAPSHOT_KEY) last."""
    paths = [(os.path.join(outdir, f"{prefix}_{m}.png"), label) for m, label in SNAPSHOT_MOMENTS]
    found = [(path, label) for path, label in paths if os.path.exists(path)]
    if found:
        found.append((snapshot_key(os.path.join(outdir, f"{prefix}_key.png")), SNAPSHOT_KEY))
    return found
