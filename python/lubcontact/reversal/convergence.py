"""Stokes-number convergence: the section-7 quantities of ensembles at several St
against those of the Stokes limit.

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal.convergence --out PREFIX \\
        --case "St 1e-2=DIR" --case "St 5e-3=DIR" [--case ...] \\
        --limit "Stokes limit (ramp)=DIR"

Each DIR holds realisations r<seed>.dat (the driver's gdot_<rate>/ folders). A
case's label must name its Stokes number (the first number in it). Every
quantity of QUANTITIES is measured on each realisation by measure.measurements()
and given as mean ± standard error over the realisations (measure.estimates();
strains as geometric means). PREFIX.md tabulates them per case and for the
limit and, for each quantity, the largest St among the cases at which it is
within TOLERANCE (5 %) of the limit's value, or 'not within 5%'; a case whose
difference to the limit is inside 2 combined standard errors (the square root
of the sum of both squares) is marked so. PREFIX.png draws sigma^l and sigma
over the steady sigma, Z_hmin and Z_c against log strain after reversal, one
curve per case with its standard-error band (compare.ensemble()).

The steady viscosity eta/eta_f = sigma_bar / (eta_f gdot) is given when gdot
is known, from a folder named gdot_<rate> or else from the label's St;
otherwise the steady sigma itself.
"""

import argparse
import os
import re
import sys

import numpy as np

from .. import compare
from . import measure
from .protocol import shear_rate

# (key of measure.measurements(), label); the first quantity present of eta_r and s_bar is used
QUANTITIES = [("contact_share", "steady sigma^c / sigma"), ("Zc_steady", "steady Z_c"),
              ("eta_r", "steady eta / eta_f"), ("s_bar", "steady sigma"),
              ("s_l_ratio_1e-5", "sigma^l(1e-5) / steady sigma^l"),
              ("s_l_ratio_1e-4", "sigma^l(1e-4) / steady sigma^l"),
              ("s_l_plateau_ratio", "mean sigma^l over strain %g..%g / steady sigma^l"
               % measure.PLATEAU),
              ("Zhmin_min_strain", "strain of the Z_hmin minimum"),
              ("spin_steady", "steady spin")]
# the curves drawn: (column of compare.QUANTITIES)
CURVES = ("s_l", "s", "Zhmin", "Zc")
TOLERANCE = 0.05
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def stokes_of(label):
    """The Stokes number a case's label names (its first number)."""
    found = NUMBER.search(label)
    if not found:
        raise ValueError(f"the case label {label!r} names no Stokes number (e.g. 'St 1e-2')")
    return float(found.group())


def rate_of(directory, label=None):
    """gdot of a folder gdot_<rate>, else of the St the label names, else None."""
    name = os.path.basename(os.path.normpath(directory))
    found = re.fullmatch(r"gdot_(" + NUMBER.pattern + ")", name)
    if found:
        return float(found.group(1))
    try:
        return shear_rate(stokes_of(label)) if label else None
    except ValueError:
        return None


def case_estimates(tables, rate=None):
    """{key: measure.Estimate} of the realisations (tables: {seed: table}), with eta_r
    when the rate is known."""
    return measure.estimates([tables[s] for s in sorted(tables)], rate=rate)


def difference(case, limit):
    """(relative difference case/limit - 1, whether |case - limit| <= 2 combined SE);
    strains compared as ratios of geometric means."""
    combined = float(np.hypot(case.se, limit.se))
    if case.log:
        relative = 10 ** (case.mean - limit.mean) - 1
    else:
        relative = case.mean / limit.mean - 1 if limit.mean != 0 else float("inf")
    return float(relative), bool(abs(case.mean - limit.mean) <= 2 * combined)


def largest_within(key, cases, limit):
    """The largest St of the cases whose key is within TOLERANCE of the limit's, or None."""
    close = [st for st, est in cases.items()
             if abs(difference(est[key], limit[key])[0]) <= TOLERANCE]
    return max(close) if close else None


def quantities(cases, limit):
    """The QUANTITIES every ensemble has (eta_r rather than s_bar when known)."""
    ensembles = list(cases.values()) + [limit]
    keys = [k for k, _ in QUANTITIES if all(k in e for e in ensembles)]
    return [k for k in keys if not (k == "s_bar" and "eta_r" in keys)]


def cell(case, limit):
    relative, inside = difference(case, limit)
    return (f"{measure.estimate_text(case)} ({relative:+.1%}"
            + (", inside 2 SE" if inside else "") + ")")


def table(cases, labels, limit, limit_label, counts):
    """PREFIX.md's lines; cases: {St: estimates}, labels: {St: label}."""
    order = sorted(cases, reverse=True)
    names = dict(QUANTITIES)
    lines = [f"# Stokes-number convergence against `{limit_label}` ({counts[limit_label]} "
             "realisations)", "",
             "Each value is the mean ± standard error over the realisations (strains: geometric "
             "mean ± SE in decades, dec); in brackets the difference to the limit, and "
             "'inside 2 SE' when it is within twice the combined standard error. The last "
             f"column is the largest St at which the quantity is within {TOLERANCE:.0%} of "
             "the limit's value.", "",
             "| quantity | " + " | ".join(f"{labels[st]} ({counts[labels[st]]})" for st in order)
             + f" | {limit_label} | largest St within {TOLERANCE:.0%} |",
             "| --- |" + " --- |" * (len(order) + 2)]
    for key in quantities(cases, limit):
        st = largest_within(key, cases, limit)
        lines.append(f"| {names[key]} | "
                     + " | ".join(cell(cases[s][key], limit[key]) for s in order)
                     + f" | {measure.estimate_text(limit[key])} | "
                     + (f"{st:g}" if st is not None else f"not within {TOLERANCE:.0%}") + " |")
    return lines


def draw(curves, path):
    """PREFIX.png: CURVES against log strain, one line with its SE band per ensemble;
    curves: {label: compare.ensemble()}."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = {c: name for c, _, name in compare.QUANTITIES}
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for ax, column in zip(axes.flat, CURVES):
        for k, (label, (strain, data)) in enumerate(curves.items()):
            mean, se, _ = data[column]
            line, = ax.plot(strain, mean, label=label, ls="--" if k == len(curves) - 1 else "-")
            ax.fill_between(strain, mean - se, mean + se, color=line.get_color(), alpha=0.25)
        ax.set_xscale("log")
        ax.set_xlabel("strain after reversal")
        ax.set_ylabel(names[column])
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def load(label, directory):
    tables = compare.load(directory)
    if not tables:
        raise SystemExit(f"convergence: no r<seed>.dat in {directory}")
    return tables


def main(argv=None, prog=None):
    parser = argparse.ArgumentParser(prog=prog or "python3 -m lubcontact.reversal.convergence",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="PREFIX of PREFIX.md and PREFIX.png")
    parser.add_argument("--case", type=compare.labelled, action="append", required=True,
                        metavar="'St X=DIR'", help="an ensemble at a Stokes number (repeat)")
    parser.add_argument("--limit", type=compare.labelled, required=True, metavar="LABEL=DIR",
                        help="the Stokes-limit ensemble (e.g. the rate ramp)")
    args = parser.parse_args(argv)
    print("\n".join(write(args.out, args.case, args.limit)))
    return 0


def write(prefix, case_dirs, limit_dir):
    """PREFIX.md and PREFIX.png of the cases [(label, DIR)] against the limit
    (label, DIR); returns the table's lines."""
    cases, labels, counts, curves = {}, {}, {}, {}
    for label, directory in list(case_dirs) + [limit_dir]:
        tables = load(label, directory)
        counts[label] = len(tables)
        curves[label] = compare.ensemble(tables)
        est = case_estimates(tables, rate_of(directory, label))
        if (label, directory) == tuple(limit_dir):
            limit = est
        else:
            st = stokes_of(label)
            cases[st], labels[st] = est, label
    lines = table(cases, labels, limit, limit_dir[0], counts)
    with open(prefix + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    draw(curves, prefix + ".png")
    return lines


if __name__ == "__main__":
    sys.exit(main())
