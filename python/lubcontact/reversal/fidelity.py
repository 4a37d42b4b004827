"""The fidelity study of docs/fidelity.md: which choice of the model, the
protocol or the code moves the reversal transient, and by how much.

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal.fidelity \\
        [--only NAME ...] [--jobs J] [--no-run] [--out DIR]

Each variant is one run of the driver (python3 -m lubcontact.reversal) on the
settings of BASE changed by the variant's own arguments; the driver resumes a
variant whose folder holds finished realisations, so rerunning the study
runs only what is missing.  Then DIR/fidelity.md tabulates the section-7
quantities of every variant (mean and standard error over realisations) and
DIR/fidelity_<figure>.png overlays the curves after reversal of each list of
FIGURES; both cover every variant with finished realisations in DIR.  After
reversal the tables give sigma^l over its steady value and over the steady total
shear stress, the peak over measure.SURGE_WINDOW and the true maximum over every
strain (with the share of realisations whose window peak is the window's first
point), and the surge verdict for several starts of the window.

Bold: a cell is in bold when its variant differs from `default` beyond chance, over
all the report's cells at once: per cell a two-sided Welch t-test against default
(significance.welch), then Holm's step-down procedure over every tested cell of the
tables (the family) at a family-wise error rate of 5 % (significance.holm).  Both
standard errors zero: bold when the means differ (a deterministic difference),
never when they are the same to the 3 significant digits printed.  One realisation
(or non-finite values): no test, never bold.  The report's header gives the
family's size M, how many cells are flagged, and how many the former
two-standard-error rule would flag (and about how many of those chance alone would
give).
"""

import argparse
import os
import subprocess
import sys
from typing import NamedTuple

import numpy as np

from .. import analysis, compare
from . import runner
from .convergence import case_estimates, difference, rate_of
from .criteria import CRITERIA, paper_value_text
from .measure import SURGE_ABOVE, SURGE_STARTS, SURGE_WINDOW, estimate_text
from .significance import FAMILY_RATE, TWO_SIGMA_RATE, holm, welch

# N 400, phi 0.54, St 1e-2 (gdot 0.001) at a uniform rate, 4 realisations, and the
# pre-shear the page's runs had (the quick scale's until it was lengthened; variant pre6
# is the paper's)
BASE = ["--scale", "quick", "--realisations", "4", "--override", "rates", "0.001",
        "--ramp", "no", "--override", "pre_strain", "1.5"]


class Variant(NamedTuple):
    name: str       # its folder under DIR
    label: str
    args: list      # driver arguments after BASE (a later one wins)


def pair_options(words):
    return ["--override", "pair_options", words]


RAMP = ["--ramp", "yes"]    # the Stokes limit after reversal (performance.md section 6)
N2000 = ["--override", "N", "2000", "--override", "post_strain", "0.3"]
# the paper's N for one realisation: the steady state and the transient to 1e-2
N5000 = ["--override", "N", "5000", "--override", "post_strain", "0.11", "--realisations", "1"]
STOCK = ["--override", "model", "stock"]
PAPER_SCALE = ["--scale", "paper", "--override", "pre_strain", "6"]
# pre-shear 0.5 (steady from about 0.2 at N 5000), rest 0.1, to 0.11 after reversal
SHORT = ["--override", "pre_strain", "0.5", "--override", "rest_strain", "0.1",
         "--override", "post_strain", "0.11"]

VARIANTS = [
    Variant("default", "defaults, St 1e-2", []),
    Variant("st5e-3", "St 5e-3", ["--override", "rates", "0.0005"]),
    Variant("stokes", "Stokes limit after reversal (rate ramp)", RAMP),
    Variant("series_paper", "series paper", pair_options("series paper")),
    Variant("pump_kk", "pump kim/karrila", pair_options("pump kim/karrila")),
    Variant("centre", "shear_velocity centre", pair_options("shear_velocity centre")),
    Variant("no_overlap_lub", "lubricate_overlaps no", pair_options("lubricate_overlaps no")),
    Variant("gap_diameter", "gap_scale diameter", pair_options("gap_scale diameter")),
    Variant("legacy", "legacy_spin_offset yes", pair_options("legacy_spin_offset yes")),
    Variant("legacy_st5e-3", "legacy_spin_offset yes, St 5e-3",
            pair_options("legacy_spin_offset yes") + ["--override", "rates", "0.0005"]),
    Variant("legacy_stokes", "legacy_spin_offset yes, Stokes limit after reversal",
            pair_options("legacy_spin_offset yes") + RAMP),
    Variant("dt_half", "dt 5e-4", ["--override", "dt", "0.0005"]),
    Variant("unbroken", "one unbroken run after reversal (sampling print)",
            ["--override", "sampling", "print"]),
    Variant("pre6", "pre-shear strain 6", ["--override", "pre_strain", "6"]),
    Variant("mix_volume", "mixture by volume", ["--override", "mixture", "volume"]),
    Variant("n2000", "N 2000", N2000),
    Variant("legacy_n2000", "legacy_spin_offset yes, N 2000",
            pair_options("legacy_spin_offset yes") + N2000),
    Variant("n5000", "N 5000", N5000),
    Variant("legacy_n5000", "legacy_spin_offset yes, N 5000",
            pair_options("legacy_spin_offset yes") + N5000),
    # the paper's N and protocol lengths, as the paper scale runs them (docs/performance.md
    # section 7): BASE's rates and realisations apply, its pre-shear of 1.5 does not
    Variant("paper_scale", "paper scale: N 5000, pre-shear 6, rest 2/gdot (until still)",
            PAPER_SCALE),
    Variant("legacy_paper_scale", "legacy_spin_offset yes, paper scale",
            PAPER_SCALE + pair_options("legacy_spin_offset yes")),
    # it costs about 17 times pair lubcontact per step: a shorter protocol
    Variant("stock", "LAMMPS's gran/hooke/history + lubricate/poly (pre-shear 1)",
            STOCK + ["--override", "pre_strain", "1.0", "--override", "post_strain", "0.12"]),
    # the stock route at the paper's N can afford only a short protocol;
    # legacy_short measures what shortening it does where both can be run
    Variant("legacy_short", "legacy_spin_offset yes, short protocol",
            pair_options("legacy_spin_offset yes") + SHORT),
    Variant("stock_short", "LAMMPS's styles, short protocol", STOCK + SHORT),
    Variant("stock_n5000", "LAMMPS's styles, short protocol, N 5000",
            STOCK + SHORT + ["--override", "N", "5000", "--realisations", "1"]),
]
BY_NAME = {v.name: v for v in VARIANTS}
# DIR/fidelity_<name>.png: the variants each overlays (those with output)
FIGURES = {"stokes": ["default", "st5e-3", "stokes"],
           "model": ["default", "series_paper", "pump_kk", "centre", "no_overlap_lub",
                     "gap_diameter", "mix_volume"],
           "legacy": ["default", "legacy", "legacy_st5e-3", "legacy_stokes"],
           "protocol": ["default", "dt_half", "unbroken", "pre6"],
           "size": ["default", "legacy", "n2000", "legacy_n2000", "n5000", "legacy_n5000",
                    "paper_scale", "legacy_paper_scale"],
           "stock": ["default", "legacy", "stock"],
           "short": ["legacy", "legacy_short", "stock", "stock_short", "legacy_n5000",
                     "stock_n5000"]}


def driver_command(variant, out, jobs):
    return ([sys.executable, "-m", "lubcontact.reversal"] + BASE + variant.args
            + ["--jobs", str(jobs), "--resume", "--out", os.path.join(out, variant.name)])


def run(variant, out, jobs):
    """Run (or resume) one variant with the driver, its output in out/<name>.log."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, variant.name + ".log"), "a") as log:
        subprocess.run(driver_command(variant, out, jobs), check=True, stdout=log,
                       stderr=subprocess.STDOUT, env=dict(os.environ))


def ensemble_dir(out, variant):
    """The folder of the variant's realisations (the driver's gdot_<rate>/), or None."""
    top = os.path.join(out, variant.name)
    if not os.path.isdir(top):
        return None
    found = sorted(d for d in os.listdir(top) if d.startswith("gdot_"))
    return os.path.join(top, found[0]) if found else None


# The tables' quantities: (key of measure.measurements, heading, what the paper
# says where criteria.CRITERIA does not give its value), each measured on every
# realisation.
STEADY = [("eta_r", "eta / eta_f", "-"), ("contact_share", "sigma^c / sigma", ""),
          ("s_l_share", "sigma^l / sigma", "1 - sigma^c / sigma"), ("Zc_steady", "Z_c", ""),
          ("Zc_P_steady", "Z_c above 1e-6 of P", "1.5 (its Z_c)"),
          ("open_close_ratio", "sigma^l opening / closing", ""),
          ("Pc_share", "P^c / P", "> 0.5"), ("spin_steady", "spin / flow's", "-"),
          ("Zc_end_rest", "Z_c, end of rest", "~0")]
PAPER = {key: paper for c in CRITERIA.values() for key, paper in c.paper.items()
         if c.figure == "1"}


def strain_text(x):
    """A strain as the tables' headings write it: 2e-4, 0.1."""
    return f"{x:g}" if x >= 1e-3 else f"{x:.0e}".replace("e-0", "e-")


WINDOW = "..".join(map(strain_text, SURGE_WINDOW))
REVERSAL = [("s_l_ratio_1e-5", "sigma^l(1e-5) / steady", "~1 (<= 1e-4)"),
            ("s_l_early_min_ratio", "sigma^l minimum 1e-5..2e-4 / steady", "~1"),
            ("s_l_ratio_1e-4", "sigma^l(1e-4) / steady", ""),
            ("s_l_plateau_ratio", "sigma^l plateau 3e-4..1e-2 / steady", "~1.5 (holds to 1e-2)"),
            ("s_l_peak_ratio", f"sigma^l peak {WINDOW} / steady", ""),
            ("s_l_peak_strain", "its strain", ""),
            ("s_l_peak_at_window_start", "that peak at the window's first point (share)",
             "0 (near 1e-3)"),
            # the paper's peak is its maximum after reversal
            ("s_l_max_ratio", "sigma^l maximum (all strains) / steady",
             paper_value_text(PAPER["s_l_peak_ratio"])),
            ("s_l_max_strain", "its strain", paper_value_text(PAPER["s_l_peak_strain"])),
            ("s_l_surge", "a surge (share of realisations)", "1"),
            ("Zhmin_min_strain", "Z_hmin minimum: strain", ""),
            ("Pl_min_share", "min P^l / P", "< 0"),
            ("s_ln_plateau_share", "sigma^l normal share 3e-4..1e-2", "> 0.5"),
            ("s_lo_plateau_share", "sigma^l opening share 3e-4..1e-2", "> 0.5"),
            ("A_xy_sign_change_strain", "A_12 changes sign: strain", "~1"),
            ("s_min_share", "min sigma / steady", "< 1"),
            ("Zc_end", "Z_c at the end", "recovers"),
            ("spin_at_1e-2", "spin(1e-2) / flow's", "-")]
# the same transient sigma^l over the steady total shear stress (the paper's figures')
OVER_S = [("s_l_1e-5_over_s", "sigma^l(1e-5) / sigma_bar", ""),
          ("s_l_early_min_over_s",
           f"sigma^l minimum 1e-5..{strain_text(SURGE_WINDOW[0])} / sigma_bar", ""),
          ("s_l_1e-4_over_s", "sigma^l(1e-4) / sigma_bar", ""),
          ("s_l_plateau_over_s", "sigma^l plateau 3e-4..1e-2 / sigma_bar", ""),
          ("s_l_peak_over_s", f"sigma^l peak {WINDOW} / sigma_bar", ""),
          ("s_l_max_over_s", "sigma^l maximum (all strains) / sigma_bar", "")]
# the surge verdict (share of realisations) for other starts of the window
SURGE_BY_START = [("s_l_surge_from_" + start, f"from {start}"
                   + (" (the verdict's)" if float(start) == SURGE_WINDOW[0] else ""), "")
                  for start in SURGE_STARTS]
TABLES = [("Steady state and rest", STEADY), ("After reversal", REVERSAL),
          ("After reversal, over the steady total stress", OVER_S),
          ("Surge by window start", SURGE_BY_START)]


def paper_value(key, said):
    """The paper's value of a quantity: criteria.CRITERIA's, else what the row says."""
    return paper_value_text(PAPER[key]) if key in PAPER else said


def differs(est, reference):
    """The former rule, now only counted: more than two combined standard errors
    apart, and by more than the 3 significant digits the tables print."""
    relative, inside = difference(est, reference)
    return not inside and abs(relative) > 1e-3


def family(measured, tables=TABLES):
    """{(variant, key): Welch p-value against default} of every cell of the tables that
    has a test (significance.welch; each quantity once)."""
    reference = measured.get("default", {})
    keys = list(dict.fromkeys(k for _, rows in tables for k, _, _ in rows))
    tested = {}
    for name, est in measured.items():
        for key in keys if name != "default" else ():
            p = welch(est.get(key), reference.get(key))
            if p is not None:
                tested[(name, key)] = p
    return tested


def flagged(tested, rate=FAMILY_RATE):
    """The cells of the family Holm's procedure rejects at the family-wise rate."""
    cells = list(tested)
    return {c for c, r in zip(cells, holm([tested[c] for c in cells], rate)) if r}


def rule_lines(measured, tested, bold):
    """The header's statement of the bold rule with its counts."""
    reference = measured.get("default", {})
    old = sum(differs(measured[name][key], reference[key]) for name, key in tested)
    m = len(tested)
    return [f"**Bold**: different from `default` beyond chance over the whole report. Each "
            "cell is tested against `default`'s by a two-sided Welch t-test on its mean ± "
            "standard error over realisations (strains in decades; Welch-Satterthwaite "
            "degrees of freedom), then Holm's step-down procedure over every tested cell of "
            f"the tables below together (the family) holds the family-wise error rate at "
            f"{FAMILY_RATE:.0%}. Cells without a test are never bold: a variant with one "
            "realisation (or default with one), and values that are not finite. Where both "
            "standard errors are zero, the same means (to the 3 significant digits printed) "
            "count as p = 1 (never bold) and different means as p = 0 (a deterministic "
            "difference: bold).", "",
            f"The family: M = {m} cells; Holm flags {len(bold)}. The former rule (more than "
            f"two combined standard errors apart) would flag {old}; chance alone would make "
            f"about {TWO_SIGMA_RATE:.3f} M = {TWO_SIGMA_RATE * m:.0f} such flags (M times the "
            "two-sided 2-sigma rate of a normal variable): approximate, since the variants "
            "share their seeds with `default` (their cells are correlated) and with few "
            "realisations the standard errors are themselves uncertain (which raises the "
            "rate).", ""]


def cell(est, bold=False):
    """'mean ± se' (one realisation: its value), in bold when flagged."""
    if est is None or not np.isfinite(est.mean):
        return "-"
    if est.n < 2:    # one realisation: no standard error
        return estimate_text(est).split(" ±")[0]
    text = estimate_text(est)
    return f"**{text}**" if bold else text


def table_lines(measured, rows, labels, bold=frozenset()):
    """A markdown table, one row per variant, one column per quantity; the cells
    (variant, key) of bold in bold; the paper's row when it says anything."""
    papers = [paper_value(k, p) for k, _, p in rows]
    lines = ["| variant | n | " + " | ".join(h for _, h, _ in rows) + " |",
             "|---|---|" + "---|" * len(rows)]
    if any(papers):
        lines.append("| paper | | " + " | ".join(papers) + " |")
    for name, est in measured.items():
        n = est["s_bar"].n
        lines.append(f"| {labels[name]} | {n} | " + " | ".join(
            cell(est.get(k), (name, k) in bold) for k, _, _ in rows) + " |")
    return lines


def finished_tables(directory):
    """{seed: table} of the realisations in directory that ran to their end."""
    return {seed: t for seed, t in compare.load(directory).items()
            if runner.finished(directory, seed)}


def common_strains(ensembles):
    """The first ensemble's output strains after reversal that every ensemble spans."""
    last = min(min(analysis.reversed_phase(t)["strain"][-1] for t in tables.values())
               for tables in ensembles)
    first = next(iter(next(iter(ensembles)).values()))
    strain = analysis.reversed_phase(first)["strain"]
    return strain[(strain >= compare.STRAINS[0] * (1 - 1e-3)) & (strain <= last * (1 + 1e-9))]


def report(out):
    """DIR/fidelity.md and DIR/fidelity_<figure>.png of the variants that have output."""
    found = {v.name: ensemble_dir(out, v) for v in VARIANTS}
    tables = {name: finished_tables(d) for name, d in found.items() if d}
    tables = {name: t for name, t in tables.items() if t}
    labels = {v.name: v.label for v in VARIANTS}
    measured = {name: case_estimates(t, rate_of(found[name])) for name, t in tables.items()}
    tested = family(measured)
    bold = flagged(tested)
    lines = ["# Fidelity study: the section-7 quantities of every variant", "",
             "Mean ± standard error over realisations (n; one realisation: its value). "
             "Steady values are means over the second half of the pre-shear; sigma^l after "
             "reversal is over its steady value, and in the third table over the steady "
             "total shear stress sigma_bar. The window of the peak and of the surge verdict "
             f"is {WINDOW} (a surge: its maximum more than {SURGE_ABOVE:.0%} above every point "
             "before it); the last table moves its start. Written by "
             "`python3 -m lubcontact.reversal.fidelity`.", ""]
    lines += rule_lines(measured, tested, bold)
    for title, rows in TABLES:
        lines += [f"## {title}", ""] + table_lines(measured, rows, labels, bold) + [""]
    for figure, names in FIGURES.items():
        members = [BY_NAME[n] for n in names if n in tables]
        if len(members) < 2:
            continue
        loaded = {v.label: tables[v.name] for v in members}
        strain = common_strains(loaded.values())
        ensembles = {label: compare.ensemble(tables, strain) for label, tables in loaded.items()}
        compare.draw(ensembles, os.path.join(out, f"fidelity_{figure}.png"))
        lines += [f"![{figure}](fidelity_{figure}.png)", ""]
    path = os.path.join(out, "fidelity.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


def main(argv=None, prog=None):
    parser = argparse.ArgumentParser(prog=prog or "python3 -m lubcontact.reversal.fidelity",
                                     description=__doc__.split("\n\n")[0],
                                     epilog=" ".join(__doc__.split("\n\n")[-1].split()))
    parser.add_argument("--only", nargs="+", choices=sorted(BY_NAME), default=None,
                        help="run these variants only (default: all)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--no-run", action="store_true",
                        help="run nothing: report what DIR holds")
    parser.add_argument("--out", default=os.path.join("results", "fidelity"), metavar="DIR")
    args = parser.parse_args(argv)
    chosen = [BY_NAME[n] for n in args.only] if args.only else VARIANTS
    if not args.no_run:
        for variant in chosen:
            print(f"fidelity: {variant.name}: {variant.label}", flush=True)
            run(variant, args.out, args.jobs)
    print(f"fidelity: wrote {report(args.out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
