"""Where the quick scale's pre-shear becomes steady (SCALES['quick'] in
python/lubcontact/reversal/protocol.py; docs/tutorial_reversal.md, section 6):
N 400, phi 0.54, set base, dt 1e-3, a long pre-shear of strain 8 at the quick
scale's faster rate, gdot 3e-3 (St 0.03), each seed its own packing.

    PYTHONPATH=python /usr/bin/python3 bench/quick_preshear.py --run DIR [--only CASE ...]
    PYTHONPATH=python /usr/bin/python3 bench/quick_preshear.py --report DIR

--run runs the realisations of CASES one after the other (one LAMMPS process)
into DIR/<case>/r<seed>.dat and log.r<seed>, skipping those whose log says
they finished; --report prints, from what DIR holds, per window of 0.5 strain
of the pre-shear the mean ± standard error over the seeds of the steady
quantities, the late plateau (strain 4 to 8) and, per candidate pre_strain P,
the deck's steady window (the second half of the pre-shear's points, P/2 to
P) against the plateau; a window counts as different from the plateau when
its paired difference (seed by seed) fails a t-test with the Holm correction
over that quantity's windows in the table.  It writes the tables to --csv (default
bench/results/quick_preshear.csv and quick_preshear_runs.csv, the values per
seed).
  R: the whole pre-shear at gdot 3e-3, points every 0.1 of strain.
  F5: its first 4 at 5 gdot (St 0.15, fast_pre_strain/fast_pre_rate), then 4
      at gdot with the points: against R's plateau, whether the fast part is
      fine at this St.
  S: a pre-shear of 4 at the quick scale's slower rate, gdot 1.5e-3 (St
      0.015), seeds 1 to 4: against R's plateau, whether it settles alike.
"""

import argparse
import csv
import os
import subprocess
import sys

import numpy as np
from scipy import stats

from lubcontact import analysis
from lubcontact.reversal import launcher, runner
from lubcontact.reversal.protocol import ETA_F

GDOT = 0.003
BASE = ["-var", "N", "400", "-var", "phi", "0.54", "-var", "gdot", str(GDOT), "-var", "dt", "0.001",
        "-var", "set", "base", "-var", "pre_strain", "8", "-var", "rest_strain", "0.01",
        "-var", "post_strain", "0.1", "-var", "per_decade", "2"]
# case: (seeds, deck words after BASE's; the first -var of a name wins)
CASES = {
    "R": (range(1, 9), ["-var", "npoints", "80"]),
    "F5": (range(1, 9), ["-var", "fast_pre_strain", "4", "-var", "fast_pre_rate", "5",
                         "-var", "npoints", "40"]),
    "S": (range(1, 5), ["-var", "gdot", "0.0015", "-var", "pre_strain", "4",
                        "-var", "npoints", "40"]),
}
RATES = {"S": 0.0015}     # a case's gdot where it is not GDOT
STEADY = [("eta_r", "eta/eta_f"), ("contact_share", "sigma^c/sigma"), ("Zc_steady", "Z_c"),
          ("open_close_ratio", "sigma^l opening/closing"), ("A_xy_steady", "A_12")]
WINDOW = 0.5
PLATEAU = (4.0, 8.0)
BLOCKS = ((0.0, 0.5), (0.5, 1.5), (1.5, 4.0))
CANDIDATES = (1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0)
ALPHA = 0.05


def run_one(out, case, seed):
    d = os.path.join(out, case)
    os.makedirs(d, exist_ok=True)
    words = ["-var", "seed", str(seed), "-var", "out", os.path.join(d, f"r{seed}.dat"),
             "-var", "pdf_prefix", os.path.join(d, f"pdf_r{seed}")] + CASES[case][1] + BASE
    subprocess.run([launcher(), "-in", "in.reversal", "-log", os.path.join(d, f"log.r{seed}"),
                    "-screen", "none", "-nocite"] + words, cwd=runner.deck_dir(), check=True)


def run(out, cases):
    for case in cases:
        for seed in CASES[case][0]:
            if not runner.finished(os.path.join(out, case), seed):
                run_one(out, case, seed)
                print(f"quick_preshear: {case} seed {seed} done", flush=True)


def tables(out, case):
    """The finished realisations' tables of a case, by seed."""
    return {s: analysis.read_table(os.path.join(out, case, f"r{s}.dat"))
            for s in CASES[case][0] if runner.finished(os.path.join(out, case), s)}


def steady_values(table, lo, hi, rate=GDOT):
    """STEADY's quantities over phase 1's points with lo < strain <= hi (rate: the run's
    gdot, for eta/eta_f)."""
    pre = np.flatnonzero(table["phase"] == 1)
    strain = table["strain"][pre]
    pre = pre[(strain > lo + 1e-9) & (strain <= hi + 1e-9)]
    if len(pre) == 0:
        raise ValueError(f"no pre-shear points in ({lo:g}, {hi:g}]")
    m = {c: float(np.mean(table[c][pre])) for c in ("s", "s_c", "Zc", "s_lo", "s_lc", "A_xy")}
    return dict(eta_r=m["s"] / (ETA_F * rate), contact_share=m["s_c"] / m["s"], Zc_steady=m["Zc"],
                open_close_ratio=m["s_lo"] / m["s_lc"], A_xy_steady=m["A_xy"])


def compare(runs, ref, windows, ref_runs=None, rate=GDOT):
    """Per window and quantity: mean, SE over the seeds, the paired difference from the
    reference window (mean and SE; of ref_runs, at GDOT, if given: the same seeds) and
    its two-sided t-test's p-value; rate: the gdot of runs."""
    rows = []
    ref_runs = runs if ref_runs is None else ref_runs
    seeds = [seed for seed in runs if seed in ref_runs]
    for lo, hi in windows:
        vals = [steady_values(runs[seed], lo, hi, rate) for seed in seeds]
        refs = [steady_values(ref_runs[seed], *ref) for seed in seeds]
        for key, name in STEADY:
            v = np.array([m[key] for m in vals])
            d = v - np.array([m[key] for m in refs])
            se_d = float(analysis.standard_error(d))
            if len(d) > 1 and se_d > 0:
                p = float(2 * stats.t.sf(abs(np.mean(d)) / se_d, len(d) - 1))
            else:
                p = 1.0
            rows.append(dict(lo=lo, hi=hi, quantity=name, mean=float(np.mean(v)),
                             se=float(analysis.standard_error(v)), diff=float(np.mean(d)),
                             diff_se=se_d, p=p, sd=float(np.std(v, ddof=1)) if len(v) > 1 else 0.0))
    holm(rows)
    return rows


def print_bias(rows, realisations=2):
    """Per candidate P: each quantity's bias (its deck window's mean minus the plateau's)
    over the standard error a run of `realisations` realisations has there (the seeds'
    standard deviation / sqrt(realisations))."""
    names = [n for _, n in STEADY]
    print(f"## The deck window's bias from the plateau, over the standard error of "
          f"{realisations} realisations (the quick scale's)\n")
    print("| P | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for lo, hi in dict.fromkeys((r["lo"], r["hi"]) for r in rows):
        mine = {r["quantity"]: r for r in rows if r["lo"] == lo and r["hi"] == hi}
        print(f"| {hi:g} | " + " | ".join(
            f"{mine[n]['diff'] / (mine[n]['sd'] / np.sqrt(realisations)):+.2f}" for n in names) + " |")
    print()


def holm(rows):
    """Marks each row 'different' by Holm's step-down rule at ALPHA, the family of a
    row being its quantity's rows (every window of the table for that quantity)."""
    for _, name in STEADY:
        family = [r for r in rows if r["quantity"] == name]
        order = sorted(family, key=lambda r: r["p"])
        rejecting = True
        for rank, r in enumerate(order):
            rejecting = rejecting and r["p"] <= ALPHA / (len(family) - rank)
            r["different"] = rejecting


def settles(rows):
    """Per quantity, the start of the first window from which no later window differs."""
    out = {}
    for _, name in STEADY:
        mine = [r for r in rows if r["quantity"] == name]
        start = None
        for r in reversed(mine):
            if r["different"]:
                break
            start = r["lo"]
        out[name] = start
    return out


def fmt(mean, se):
    return f"{mean:.3g} ± {se:.2g}"


def print_table(title, rows, label):
    names = [n for _, n in STEADY]
    print(f"## {title}\n")
    print("| " + label + " | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for lo, hi in dict.fromkeys((r["lo"], r["hi"]) for r in rows):
        cells = []
        for name in names:
            r = next(r for r in rows if r["lo"] == lo and r["hi"] == hi and r["quantity"] == name)
            cell = f"{fmt(r['mean'], r['se'])} [{r['diff'] / r['diff_se'] if r['diff_se'] else 0:+.1f}]"
            cells.append(f"**{cell}**" if r["different"] else cell)
        print(f"| {lo:g}-{hi:g} | " + " | ".join(cells) + " |")
    print()


def write_csv(path, rows, case, table):
    with open(path, "a" if os.path.exists(path) else "w", newline="") as f:
        w = csv.writer(f)
        if f.tell() == 0:
            w.writerow(["case", "table", "lo", "hi", "quantity", "mean", "se", "diff_from_plateau",
                        "diff_se", "p", "different_holm"])
        for r in rows:
            w.writerow([case, table, r["lo"], r["hi"], r["quantity"], f"{r['mean']:.6g}",
                        f"{r['se']:.4g}", f"{r['diff']:.4g}", f"{r['diff_se']:.4g}",
                        f"{r['p']:.4g}", int(r["different"])])


def write_runs(path, runs_by_case):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "seed", "lo", "hi"] + [k for k, _ in STEADY])
        for case, runs in runs_by_case.items():
            for seed, t in runs.items():
                strain = t["strain"][t["phase"] == 1]
                first = WINDOW * np.floor((np.min(strain) - 1e-9) / WINDOW)
                for lo in np.arange(first, np.max(strain) - 1e-9, WINDOW):
                    m = steady_values(t, lo, lo + WINDOW, RATES.get(case, GDOT))
                    w.writerow([case, seed, f"{lo:g}", f"{lo + WINDOW:g}"] +
                               [f"{m[k]:.6g}" for k, _ in STEADY])


def report(out, csv_path):
    base, _ = os.path.splitext(csv_path)
    if os.path.exists(csv_path):
        os.remove(csv_path)
    runs = tables(out, "R")
    print(f"# Quick-scale pre-shear: R, {len(runs)} seeds, N 400, gdot {GDOT:g}\n")
    if len(runs) < 2:
        return
    windows = [(lo, lo + WINDOW) for lo in np.arange(0.0, PLATEAU[1] - 1e-9, WINDOW)]
    rows = compare(runs, PLATEAU, windows)
    print_table(f"Windows of {WINDOW:g} strain against the plateau {PLATEAU[0]:g}-{PLATEAU[1]:g} "
                "(mean ± SE over seeds [paired z, the seed-by-seed difference over its SE]; bold: "
                "different, Holm at 5 % over the quantity's windows)",
                rows, "strain")
    print("Settles (first window from which none differs):",
          ", ".join(f"{n} {s:g}" if s is not None else f"{n} never" for n, s in settles(rows).items()),
          "\n")
    write_csv(csv_path, rows, "R", "windows")
    blocks = compare(runs, PLATEAU, BLOCKS)
    print_table("Blocks of the pre-shear against the plateau (chosen after reading the windows: "
                "the start, the overshoot, the rest before the plateau; Holm over the three)",
                blocks, "strain")
    write_csv(csv_path, blocks, "R", "blocks")
    deck = compare(runs, PLATEAU, [(p / 2, p) for p in CANDIDATES])
    print_table("The deck's steady window (P/2 to P) of a pre-shear P against the plateau",
                deck, "window of P")
    print_bias(deck)
    write_csv(csv_path, deck, "R", "deck_window")
    plateau = compare(runs, PLATEAU, [PLATEAU])
    print("Plateau: " + ", ".join(f"{r['quantity']} {fmt(r['mean'], r['se'])}" for r in plateau)
          + "\n")
    by_case = {"R": runs}
    fast = tables(out, "F5")
    if len(fast) >= 2:
        common = sorted(set(fast) & set(runs))
        print(f"## F5 ({len(fast)} seeds; 4 at 5 gdot, then 4 at gdot) against R's plateau\n")
        rows_f = []
        after = [(lo, lo + WINDOW) for lo in np.arange(4.0, 8.0 - 1e-9, WINDOW)]
        as_deck = [(4.0 + p / 2, 4.0 + p) for p in (1.0, 2.0, 3.0, 4.0)]
        for lo, hi in after + as_deck:
            vals = {s: steady_values(fast[s], lo, hi) for s in common}
            refs = {s: steady_values(runs[s], *PLATEAU) for s in common}
            for key, name in STEADY:
                v = np.array([vals[s][key] for s in common])
                d = v - np.array([refs[s][key] for s in common])
                se_d = float(analysis.standard_error(d))
                p = float(2 * stats.t.sf(abs(np.mean(d)) / se_d, len(d) - 1)) if se_d > 0 else 1.0
                rows_f.append(dict(lo=lo, hi=hi, quantity=name, mean=float(np.mean(v)),
                                   se=float(analysis.standard_error(v)), diff=float(np.mean(d)),
                                   diff_se=se_d, p=p, sd=float(np.std(v, ddof=1))))
        holm(rows_f)
        print_table("F5's windows after the switch at 4 (then the deck's window of P - 4 "
                    "points at gdot) against R's plateau (paired by seed)", rows_f, "strain")
        write_csv(csv_path, rows_f, "F5", "after_switch")
        by_case["F5"] = fast
    slow = tables(out, "S")
    if len(slow) >= 2:
        windows = [(lo, lo + WINDOW) for lo in np.arange(0.0, 4.0 - 1e-9, WINDOW)]
        rows_s = compare(slow, PLATEAU, windows + [(p / 2, p) for p in (1.5, 2.0, 3.0, 4.0)],
                         ref_runs=runs, rate=RATES["S"])
        print_table(f"S ({len(slow)} seeds, gdot {RATES['S']:g}, St 0.015): windows of "
                    f"{WINDOW:g}, then the deck windows of P 1.5, 2, 3, 4, against R's "
                    "plateau at gdot 3e-3 (paired by seed)", rows_s, "strain")
        write_csv(csv_path, rows_s, "S", "slow_rate")
        by_case["S"] = slow
    write_runs(base + "_runs.csv", by_case)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="bench/quick_preshear.py",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--run", metavar="DIR", help="run the cases into DIR")
    parser.add_argument("--report", metavar="DIR", help="print the tables of DIR")
    parser.add_argument("--only", nargs="+", choices=sorted(CASES), default=["R"])
    parser.add_argument("--csv", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                      "results", "quick_preshear.csv"))
    args = parser.parse_args(argv)
    if not (args.run or args.report):
        parser.error("give --run DIR or --report DIR")
    if args.run:
        run(os.path.abspath(args.run), args.only)
    if args.report:
        report(os.path.abspath(args.report), args.csv)
    return 0


if __name__ == "__main__":
    sys.exit(main())
