"""The measurements behind the paper scale's cheaper protocol (in.reversal's
fast_pre_strain/fast_pre_rate and rest_until_still; docs/performance.md,
"The paper scale's cost"): N 400, seeds 1 to 4, gdot 1e-3 (St 1e-2).

    PYTHONPATH=python /usr/bin/python3 bench/protocol_cost.py --run DIR [--only CASE ...]
    PYTHONPATH=python /usr/bin/python3 bench/protocol_cost.py --report DIR

--run runs the realisations of CASES (at most --jobs at once, default 2) into
DIR/<case>/r<seed>.dat and log.r<seed>, skipping those whose log says they
finished; --report prints the tables from what DIR holds:
  fast pre-shear: F5 (strain 4 at 5 gdot, St 5e-2, then 2 at gdot; F10 at
    10 gdot, St 0.1) against
    R (the whole pre-shear of 6 at gdot): the steady values over the deck's
    window (the second half of the points at gdot) and over windows of 0.5
    strain after the switch (does the running mean settle, and where);
  rest until still: B2 (rest_until_still yes) against B1 (the full rest
    2/gdot), the same seeds, so the same pre-shear bit for bit: after
    reversal, per quantity, the largest difference of the means over every
    point, against the full rest's standard error there;
  the rest's steps: every case with rest_until_still yes (B2, B3 at gdot
    5e-4, C with the repulsion set rep_1e-6, D5000 at N 5000).
"""

import argparse
import concurrent.futures
import os
import re
import subprocess
import sys

import numpy as np

from lubcontact import analysis
from lubcontact.reversal import launcher, runner
from lubcontact.reversal.protocol import ETA_F

SHORT_PRE = ["-var", "gdot", "0.001", "-var", "pre_strain", "1.5", "-var", "fast_pre_strain", "1",
             "-var", "fast_pre_rate", "5", "-var", "npoints", "10"]
LONG_PRE = ["-var", "gdot", "0.001", "-var", "pre_strain", "6", "-var", "rest_strain", "0.01",
            "-var", "post_strain", "0.1", "-var", "per_decade", "2"]
STILL = ["-var", "rest_until_still", "yes"]
# case: (seeds, deck words)
CASES = {
    "R": (range(1, 5), LONG_PRE + ["-var", "npoints", "60"]),
    "F5": (range(1, 5), LONG_PRE + ["-var", "fast_pre_strain", "4", "-var", "fast_pre_rate", "5",
                                    "-var", "npoints", "40"]),
    "F10": (range(1, 5), LONG_PRE + ["-var", "fast_pre_strain", "4", "-var", "fast_pre_rate", "10",
                                     "-var", "npoints", "40"]),
    "B1": (range(1, 5), SHORT_PRE + ["-var", "rest_strain", "2", "-var", "post_strain", "1",
                                     "-var", "per_decade", "6"]),
    "B2": (range(1, 5), SHORT_PRE + ["-var", "rest_strain", "2", "-var", "post_strain", "1",
                                     "-var", "per_decade", "6"] + STILL),
    "B3": (range(1, 2), ["-var", "gdot", "0.0005"] + SHORT_PRE[2:] +
           ["-var", "rest_strain", "2", "-var", "post_strain", "0.1", "-var", "per_decade", "2"]
           + STILL),
    "C": (range(1, 2), ["-var", "set", "rep_1e-6"] + SHORT_PRE +
          ["-var", "rest_strain", "2", "-var", "post_strain", "0.1", "-var", "per_decade", "2"]
          + STILL),
    "D5000": (range(1, 3), ["-var", "N", "5000", "-var", "gdot", "0.001", "-var", "pre_strain",
                            "0.5", "-var", "fast_pre_strain", "0.4", "-var", "fast_pre_rate", "10",
                            "-var", "rest_strain", "2", "-var", "post_strain", "0.1",
                            "-var", "npoints", "60", "-var", "per_decade", "2"] + STILL),
}
STEADY = [("eta_r", "eta/eta_f"), ("contact_share", "sigma^c/sigma"), ("Zc_steady", "Z_c"),
          ("Pc_share", "P^c/P"), ("open_close_ratio", "sigma^l opening/closing"),
          ("A_xy_steady", "A_12")]
TRANSIENT = ["s", "s_l", "s_c", "P", "P_l", "P_c", "Zc", "Zhmin", "A_xy", "h", "spin"]
STILL_LINE = re.compile(r"the rest was still after (\d+) steps of (\d+) ")


def run_one(case, seed, out):
    """One realisation of a case into out/case/ (N 400 unless the case says)."""
    d = os.path.join(out, case)
    os.makedirs(d, exist_ok=True)
    words = ["-var", "seed", str(seed), "-var", "out", os.path.join(d, f"r{seed}.dat"),
             "-var", "pdf_prefix", os.path.join(d, f"pdf_r{seed}")] + CASES[case][1] + \
        ["-var", "N", "400"]      # the first -var of a name wins: D5000's N stays
    subprocess.run([launcher(), "-in", "in.reversal", "-log", os.path.join(d, f"log.r{seed}"),
                    "-screen", "none", "-nocite"] + words, cwd=runner.deck_dir(), check=True)
    return case, seed


def run(out, cases, jobs):
    todo = [(c, s) for c in cases for s in CASES[c][0]
            if not runner.finished(os.path.join(out, c), s)]
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        for case, seed in pool.map(lambda t: run_one(t[0], t[1], out), todo):
            print(f"protocol_cost: {case} seed {seed} done", flush=True)


def tables(out, case):
    """The finished realisations' tables of a case, by seed."""
    return {s: analysis.read_table(os.path.join(out, case, f"r{s}.dat"))
            for s in CASES[case][0] if runner.finished(os.path.join(out, case), s)}


def mean_se(values):
    values = np.asarray(values, dtype=float)
    return float(np.mean(values)), float(analysis.standard_error(values))


def steady_values(table, lo=None, hi=None, rate=0.001):
    """The steady values of STEADY as measurements() takes them, over phase 1's points
    with lo < strain <= hi (default: its second half, the deck's window)."""
    pre = np.flatnonzero(table["phase"] == 1)
    if lo is None:
        pre = pre[len(pre) // 2:]
    else:
        strain = table["strain"][pre]
        pre = pre[(strain > lo + 1e-9) & (strain <= hi + 1e-9)]
    m = {c: float(np.mean(table[c][pre])) for c in ("s", "s_c", "Zc", "P", "P_c", "s_lo", "s_lc",
                                                    "A_xy")}
    return dict(eta_r=m["s"] / (ETA_F * rate), contact_share=m["s_c"] / m["s"], Zc_steady=m["Zc"],
                Pc_share=m["P_c"] / m["P"], open_close_ratio=m["s_lo"] / m["s_lc"],
                A_xy_steady=m["A_xy"])


def report_fast(out, case="F5"):
    """F5 against R: for a paper-scale fast part of f (its points at gdot over 6 - f, the
    deck's window their second half), F5's points over the same strains after its switch
    at 4; and F5 over windows of 0.5 after the switch.  (z: the difference from R over
    the combined standard error.)"""
    ref, fast = tables(out, "R"), tables(out, case)
    print(f"## Fast pre-shear: {case} ({len(fast)} realisations) against R ({len(ref)})\n")
    if not fast:
        return
    as_deck = [(f, 4 + (6 - f) / 2, 4 + (6 - f)) for f in (4.0, 4.5, 5.0)]
    windows = [(4.0, 4.5), (4.5, 5.0), (5.0, 5.5), (5.5, 6.0)]
    print("| quantity | R, strain 3-6 | " +
          " | ".join(f"fast {f:g} ({case} {lo:g}-{hi:g}) [z]" for f, lo, hi in as_deck) + " | " +
          " | ".join(f"{case} {lo:g}-{hi:g}" for lo, hi in windows) + " |")
    print("|" + "---|" * (2 + len(as_deck) + len(windows)))
    m_ref = [steady_values(t) for t in ref.values()]
    m_deck = [[steady_values(t, lo, hi) for t in fast.values()] for _, lo, hi in as_deck]
    m_win = [[steady_values(t, lo, hi) for t in fast.values()] for lo, hi in windows]
    for key, name in STEADY:
        r = mean_se([m[key] for m in m_ref]) if m_ref else None
        cells = [fmt(*r) if r else "-"]
        for ms in m_deck:
            v = mean_se([m[key] for m in ms])
            z = (v[0] - r[0]) / np.hypot(v[1], r[1]) if r and np.hypot(v[1], r[1]) > 0 else None
            cells.append(fmt(*v) + (f" [{z:+.1f}]" if z is not None else ""))
        cells += [fmt(*mean_se([m[key] for m in ms])) for ms in m_win]
        print(f"| {name} | " + " | ".join(cells) + " |")
    print()


def report_rest(out):
    full, still = tables(out, "B1"), tables(out, "B2")
    seeds = sorted(set(full) & set(still))
    print(f"## Rest until still (B2) against the full rest (B1): {len(seeds)} seed pairs\n")
    if len(seeds) < 2:
        return
    a = [full[s] for s in seeds]
    b = [still[s] for s in seeds]
    for x, y in zip(a, b):
        pre = x["phase"] == 1
        assert all(np.array_equal(x[n][pre], y[n][pre]) for n in x), "pre-shears differ"
    rev = a[0]["phase"] == 3
    print("| quantity | largest |mean difference| / steady sigma (or its unit) | at strain | "
          "largest |difference| / SE of the full rest | largest paired |difference| / its SE |")
    print("|---|---|---|---|---|")
    s_bar = np.mean([analysis.steady_mean(t, "s") for t in a])
    for column in TRANSIENT:
        ma, sa = analysis.average_tables([{n: t[n][rev] for n in ("strain", "phase", column)}
                                          for t in a])
        mb, _ = analysis.average_tables([{n: t[n][rev] for n in ("strain", "phase", column)}
                                         for t in b])
        diff = np.abs(mb[column] - ma[column])
        k = int(np.argmax(diff))
        scale = s_bar if column.startswith(("s", "P")) and column != "spin" else 1.0
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.where(sa[column] > 0, diff / sa[column], 0.0)
            paired = np.array([t[column][rev] for t in b]) - np.array([t[column][rev] for t in a])
            pse = analysis.standard_error(paired)
            zp = np.where(pse > 0, np.abs(np.mean(paired, axis=0)) / pse, 0.0)
        print(f"| {column} | {diff[k] / scale:.3g} | {ma['strain'][k]:.3g} | {np.max(z):.2f} | "
              f"{np.max(zp):.2f} |")
    print()


def report_still(out):
    print("## The rest's steps with rest_until_still yes\n")
    print("| case | seed | N | gdot | steps of the rest | of | time |")
    print("|---|---|---|---|---|---|---|")
    for case in ("B2", "B3", "C", "D5000"):
        for seed in CASES[case][0]:
            log = os.path.join(out, case, f"log.r{seed}")
            if not runner.finished(os.path.join(out, case), seed):
                continue
            text = open(log).read()
            words = CASES[case][1]
            n = words[words.index("N") + 1] if "N" in words else "400"
            gdot = words[words.index("gdot") + 1]
            dt = float(re.findall(r"^timestep\s+([0-9.eE+-]+)$", text, re.M)[-1])
            found = STILL_LINE.search(text)
            if found:
                steps, total = int(found.group(1)), int(found.group(2))
                print(f"| {case} | {seed} | {n} | {gdot} | {steps} | {total} | {steps * dt:g} |")
            else:
                print(f"| {case} | {seed} | {n} | {gdot} | not still: the whole rest | | |")
    print()


def fmt(mean, se):
    return f"{mean:.3g} ± {se:.2g}"


def main(argv=None):
    parser = argparse.ArgumentParser(prog="bench/protocol_cost.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("--run", metavar="DIR", help="run the cases into DIR")
    parser.add_argument("--report", metavar="DIR", help="print the tables of DIR")
    parser.add_argument("--only", nargs="+", choices=sorted(CASES), default=sorted(CASES))
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    if not (args.run or args.report):
        parser.error("give --run DIR or --report DIR")
    if args.run:
        run(os.path.abspath(args.run), args.only, args.jobs)
    if args.report:
        report_fast(os.path.abspath(args.report), "F5")
        report_fast(os.path.abspath(args.report), "F10")
        for part in (report_rest, report_still):
            part(os.path.abspath(args.report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
