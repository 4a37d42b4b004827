"""Compare ensembles of in.reversal runs after reversal, point by point.

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.compare --out PREFIX \\
        --reference LABEL=DIR --variant LABEL=DIR [--variant LABEL=DIR ...]

Each DIR holds realisations r<seed>.dat (the driver's gdot_<rate>/ folders);
realisations of the same seed start from the same packing. At every output
point of the reference after reversal with strain in [1e-5, 1] (the
variants interpolated there in log strain), for the quantities of
QUANTITIES (stresses over the realisation's own steady shear stress or
pressure, coordination numbers as they are), it gives each variant's ensemble
mean against the reference's: the difference in units of the reference's
standard error, and the mean and standard error of the per-seed (paired)
differences. Writes PREFIX.md (the largest difference of each quantity, and
where) and PREFIX.png (the curves, mean ± standard error).
"""

import argparse
import glob
import os
import re
import sys

import numpy as np

from . import analysis

# (column, normalised by the steady value of, label)
QUANTITIES = [("s", "s", "sigma / steady sigma"), ("s_l", "s", "sigma^l / steady sigma"),
              ("s_c", "s", "sigma^c / steady sigma"), ("P_l", "P", "P^l / steady P"),
              ("Zc", None, "Z_c"), ("Zhmin", None, "Z_hmin"),
              ("spin", None, "spin / flow's")]    # spin: where the tables have it
STRAINS = (1e-5, 1.0)


def load(directory):
    """{seed: table} of the realisations in a folder."""
    tables = {}
    for path in glob.glob(os.path.join(directory, "r*.dat")):
        seed = int(re.match(r"r(\d+)\.dat$", os.path.basename(path)).group(1))
        tables[seed] = analysis.read_table(path)
    return tables


def after_reversal(table):
    """Strain after reversal and {column: normalised values}."""
    rev = analysis.reversed_phase(table)
    out = {}
    for column, norm, _ in QUANTITIES:
        if column in rev:
            scale = analysis.steady_mean(table, norm) if norm else 1.0
            out[column] = rev[column] / scale
    return rev["strain"], out


def ensemble(tables, strain=None):
    """Strain and {column: (mean, standard error, per-seed values {seed: array})}.

    strain: the points to give them at (interpolated in log strain; another run's
    output points differ by the rounding of its steps); by default the first
    seed's points in the compared window."""
    seeds = sorted(tables)
    per_seed = {s: after_reversal(tables[s]) for s in seeds}
    if strain is None:
        first = per_seed[seeds[0]][0]
        strain = first[(first >= STRAINS[0] * (1 - 1e-3)) & (first <= STRAINS[1] * (1 + 1e-3))]
    for s in seeds:
        own = per_seed[s][0]
        if strain[0] < own[0] * (1 - 0.5) or strain[-1] > own[-1] * (1 + 1e-3):
            raise ValueError(f"seed {s}'s output does not span strains {strain[0]:g} to "
                             f"{strain[-1]:g}")
        per_seed[s] = (strain, {c: np.interp(np.log(strain), np.log(own), v)
                                for c, v in per_seed[s][1].items()})
    out = {}
    for column, _, _ in QUANTITIES:
        if not all(column in per_seed[s][1] for s in seeds):
            continue
        values = {s: per_seed[s][1][column] for s in seeds}
        stack = np.array([values[s] for s in seeds])
        se = analysis.standard_error(stack)
        out[column] = (stack.mean(axis=0), se, values)
    return strain, out


def compare(reference, variant):
    """{column: dict} of the largest difference between two ensembles (same points):
    in units of the reference's standard error (z_ref), and paired (z_paired)."""
    strain, ref = reference
    strain_v, var = variant
    if len(strain) != len(strain_v) or not np.allclose(strain, strain_v):
        raise ValueError("the ensembles are given at different points (see ensemble())")
    out = {}
    for column in shared_columns([ref, var]):
        m_ref, se_ref, v_ref = ref[column]
        m_var, _, v_var = var[column]
        diff = m_var - m_ref
        z_ref = np.abs(diff) / np.maximum(se_ref, 1e-300)
        common = sorted(set(v_ref) & set(v_var))
        paired = np.array([v_var[s] - v_ref[s] for s in common])
        p_mean = paired.mean(axis=0)
        p_se = analysis.standard_error(paired)
        k = int(np.argmax(z_ref))
        out[column] = dict(strain=float(strain[k]), reference=float(m_ref[k]),
                           variant=float(m_var[k]), se_ref=float(se_ref[k]),
                           z_ref=float(z_ref[k]), within=int(np.sum(z_ref <= 1.0)),
                           points=len(strain), paired=float(p_mean[k]), paired_se=float(p_se[k]),
                           max_abs_diff=float(np.max(np.abs(diff))))
    return out


def report(reference_label, results, counts):
    lines = [f"# Ensembles after reversal against `{reference_label}` "
             f"({counts[reference_label]} realisations)", "",
             f"At every output point with strain {STRAINS[0]:g} to {STRAINS[1]:g} after reversal; "
             "z = |variant mean - reference mean| / reference standard error; the largest z is "
             "given with its strain, both means, and the paired (same-seed) difference there.", ""]
    for label, comparison in results.items():
        lines += [f"## `{label}` ({counts[label]} realisations)", "",
                  "| quantity | points with z <= 1 | largest z | at strain | reference | variant "
                  "| paired difference | largest abs. difference |",
                  "|---|---|---|---|---|---|---|---|"]
        for column, _, name in QUANTITIES:
            if column not in comparison:
                continue
            c = comparison[column]
            lines.append(f"| {name} | {c['within']}/{c['points']} | {c['z_ref']:.2f} | "
                         f"{c['strain']:.3g} | {c['reference']:.4g} ± {c['se_ref']:.2g} | "
                         f"{c['variant']:.4g} | {c['paired']:+.3g} ± {c['paired_se']:.2g} | "
                         f"{c['max_abs_diff']:.3g} |")
        lines.append("")
    return lines


def shared_columns(ensembles):
    """The columns of QUANTITIES that every ensemble (ensemble()'s dict) has."""
    return [c for c, _, _ in QUANTITIES if all(c in e for e in ensembles)]


def draw(ensembles, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    columns = shared_columns([data for _, data in ensembles.values()])
    names = {column: name for column, _, name in QUANTITIES}
    fig, axes = plt.subplots(2, (len(columns) + 1) // 2, figsize=(4.4 * ((len(columns) + 1) // 2), 7))
    for ax in axes.flat[len(columns):]:
        ax.set_visible(False)
    for ax, column in zip(axes.flat, columns):
        name = names[column]
        for label, (strain, data) in ensembles.items():
            mean, se, _ = data[column]
            line, = ax.plot(strain, mean, label=label)
            ax.fill_between(strain, mean - se, mean + se, color=line.get_color(), alpha=0.25)
        ax.set_xscale("log")
        ax.set_xlabel("strain after reversal")
        ax.set_ylabel(name)
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def labelled(text):
    label, _, directory = text.partition("=")
    if not directory:
        raise argparse.ArgumentTypeError(f"expected LABEL=DIR, not {text}")
    return label, directory


def main(argv=None, prog=None):
    parser = argparse.ArgumentParser(prog=prog or "python3 -m lubcontact.compare",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="PREFIX of PREFIX.md and PREFIX.png")
    parser.add_argument("--reference", type=labelled, required=True, metavar="LABEL=DIR")
    parser.add_argument("--variant", type=labelled, action="append", required=True,
                        metavar="LABEL=DIR")
    args = parser.parse_args(argv)
    ensembles, counts = {}, {}
    for label, directory in [args.reference] + args.variant:
        tables = load(directory)
        if not tables:
            raise SystemExit(f"compare: no r<seed>.dat in {directory}")
        at = ensembles[args.reference[0]][0] if ensembles else None    # the reference's points
        ensembles[label] = ensemble(tables, at)
        counts[label] = len(tables)
    ref_label = args.reference[0]
    results = {label: compare(ensembles[ref_label], ensembles[label]) for label, _ in args.variant}
    lines = report(ref_label, results, counts)
    with open(args.out + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    draw(ensembles, args.out + ".png")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
