"""Flow curves eta(sigma) under stress control against eta(gdot) under rate control.

    /usr/bin/python3 bench/stress_flow_curve.py [--sets rep_1e-7 rep_1e-6] [--rates 0.003 0.01 0.03 0.1]
        [--seeds 1 2 3 4] [--develop 1.0] [--average 0.3] [--late-rate] [--jobs 2]
        [--from-runs RUNS_CSV] [--out PREFIX]

For each parameter set (potentials/ness_sun.lubcontact) and rate: a packing
of in.packing (N 400, phi 0.54, each seed a realisation) is sheared at the
rate for a strain of develop, then its stress is averaged over a strain of average: sigma_r,
eta_r = sigma_r / gdot.  Then fix lubcontact/shear_stress holds sigma_r
(tau 0.01, from the rate gdot) for develop, and its rate is averaged over the
same number of steps: gdot_s, eta_s = sigma_r / gdot_s (and the held stress,
to show it is sigma_r).  The repulsion k_rep is a force that does not scale
with the rate, so eta depends on sigma; without it (set base) eta would not.
Per set and rate, over the realisations: eta_r = mean(sigma_r) / gdot with
its standard error (lubcontact.analysis.standard_error), and the stress
control's as ratios of means, eta_s = mean(sigma_r) / mean(gdot_s) and
eta_s / eta_r = gdot / mean(gdot_s), with jackknife standard errors (the
mean of the realisations' ratios, kept as the column _mean_of_ratios, is
biased upwards by about var(gdot_s) / mean(gdot_s)^2: bench/NOTES.md,
2026-12-22), to bench/results/stress_flow_curve.csv, each realisation's row
to stress_flow_curve_runs.csv, the chart (both controls, estimate +-
standard error) to stress_flow_curve.png; --from-runs redoes these from a
_runs.csv without running anything.  The two
averaging windows are at different strains: the rate control's from develop
to develop + average after the start from rest, the stress control's from
2 develop + average on (strain_w_s, the strain over it, is in the runs'
file); while the state still evolves with strain the two differ for that
reason alone.  A develop of 0.2 is too short for that (the rate-controlled
viscosity rises by another 10 to 25 % past it, docs/tutorial_reversal.md
section 9), hence the default 1.0; --late-rate measures the rise.  Even
at 1.0 the rate control's window from rest was above the long-run
rate-controlled viscosity, so the two viscosities of this script are best
compared with --late-rate; bench/stress_flow_series.py measures both over
longer runs (bench/NOTES.md, 2026-12-22, the flow-curve bias).
"""

import argparse
import collections
import concurrent.futures
import csv
import os
import re
import subprocess
import sys

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "python"))
from lubcontact import launcher_path  # noqa: E402
from stress_decks import DEVELOPED, TO_STRESS_CONTROL  # noqa: E402
from lubcontact.analysis import standard_error  # noqa: E402

STRESS_TAIL = "unfix avg\n" + TO_STRESS_CONTROL + """run ${{ndev}}
fix avg all ave/time 1 1 1 f_ss[1] f_ss[5] ave running
variable w0 equal $(f_ss[2])
run ${{navg}}
print "flow: sigma_r $(v_sr:%.8g) gdot_s $(f_avg[1]:%.8g) sigma_s $(f_avg[2]:%.8g) strain_w_s $(f_ss[2]-v_w0:%.8g)"
"""

# rate control continued over the stress control's two phases (as many steps):
# the rate-controlled viscosity at the later strain window
LATE_TAIL = """run ${{ndev}}
fix late all ave/time 1 1 1 v_sxy ave running
run ${{navg}}
print "late: sigma_late $(f_late:%.8g)"
"""


def run_case(set_name, gdot, seed, args):
    row = run_deck(set_name, gdot, seed, args, STRESS_TAIL, "")
    if args.late_rate:
        text = run_deck(set_name, gdot, seed, args, LATE_TAIL, "_late", parse=False)
        m = re.search(r"^late: sigma_late (\S+)", text, re.M)
        if not m:
            raise RuntimeError(f"{set_name} {gdot:g} seed {seed}: no late result: {text[-500:]}")
        row["eta_r_late"] = float(m.group(1)) / gdot
        row["eta_r_late_over_eta_r"] = row["eta_r_late"] / row["eta_r"]
    return row


def run_deck(set_name, gdot, seed, args, tail, suffix, parse=True):
    deck = os.path.join(args.workdir, f"in.{set_name}_{gdot:g}_s{seed}{suffix}")
    with open(deck, "w") as f:
        f.write((DEVELOPED + tail).format(repo=REPO, dt=args.dt, gdot=gdot, set=set_name, tau=args.tau,
                                     develop=args.develop, average=args.average))
    proc = subprocess.run([launcher_path(), "-in", deck, "-var", "seed", str(seed), "-log",
                           deck + ".log", "-screen", "none"], capture_output=True, text=True)
    text = open(deck + ".log").read()
    if not parse:
        return text
    m = re.search(r"^flow: sigma_r (\S+) gdot_s (\S+) sigma_s (\S+) strain_w_s (\S+)", text, re.M)
    if not m:
        raise RuntimeError(f"{deck}: no result (exit {proc.returncode}): {text[-500:]}")
    sr, gs, ss, ws = map(float, m.groups())
    return dict(set=set_name, gdot_r=gdot, seed=seed, sigma_r=sr, eta_r=sr / gdot, gdot_s=gs,
                sigma_s=ss, eta_s=sr / gs, eta_s_over_eta_r=(sr / gs) / (sr / gdot),
                strain_w_r=args.average, strain_w_s=ws)


def jackknife_se(values, estimator):
    """Jackknife standard error of estimator(values) over the realisations (rows)."""
    values = np.asarray(values, dtype=float)
    n = len(values)
    if n < 2:
        return 0.0
    loo = np.array([estimator(np.delete(values, i, axis=0)) for i in range(n)])
    return float(np.sqrt((n - 1) / n * np.sum((loo - loo.mean()) ** 2)))


def summarise(runs):
    """Per (set, rate), over the realisations: eta_r = mean(sigma_r) / gdot, and the
    stress control's as a ratio of means, eta_s = mean(sigma_r) / mean(gdot_s) and
    eta_s / eta_r = gdot / mean(gdot_s), standard errors by the jackknife.  The mean of
    the realisations' ratios gdot / gdot_s (the column _mean_of_ratios, this script's
    estimator before 2026-12-22) is biased upwards by about var(gdot_s) / mean(gdot_s)^2
    (Jensen)."""
    groups = collections.defaultdict(list)
    for r in runs:
        groups[(r["set"], r["gdot_r"])].append(r)
    rows = []
    for (set_name, gdot), sel in sorted(groups.items()):
        row = dict(set=set_name, gdot_r=gdot, n=len(sel))
        sr = np.array([r["sigma_r"] for r in sel])
        gs = np.array([r["gdot_s"] for r in sel])
        row["sigma_r"], row["sigma_r_se"] = float(np.mean(sr)), float(standard_error(sr))
        row["eta_r"], row["eta_r_se"] = row["sigma_r"] / gdot, row["sigma_r_se"] / gdot
        pair = np.column_stack([sr, gs])
        row["eta_s"] = float(np.mean(sr) / np.mean(gs))
        row["eta_s_se"] = jackknife_se(pair, lambda v: np.mean(v[:, 0]) / np.mean(v[:, 1]))
        row["eta_s_over_eta_r"] = float(gdot / np.mean(gs))
        row["eta_s_over_eta_r_se"] = jackknife_se(gs, lambda v: gdot / np.mean(v))
        ratios = gdot / gs
        row["eta_s_over_eta_r_mean_of_ratios"] = float(np.mean(ratios))
        row["eta_s_over_eta_r_mean_of_ratios_se"] = float(standard_error(ratios))
        if "eta_r_late" in sel[0]:
            late = np.array([r["eta_r_late"] for r in sel])
            row["eta_r_late"], row["eta_r_late_se"] = float(np.mean(late)), float(standard_error(late))
            both = np.column_stack([late, sr])
            row["eta_r_late_over_eta_r"] = float(np.mean(late) * gdot / np.mean(sr))
            row["eta_r_late_over_eta_r_se"] = jackknife_se(
                both, lambda v: np.mean(v[:, 0]) * gdot / np.mean(v[:, 1]))
            three = np.column_stack([sr, gs, late])
            row["eta_s_over_eta_r_late"] = float(np.mean(sr) / np.mean(gs) / np.mean(late))
            row["eta_s_over_eta_r_late_se"] = jackknife_se(
                three, lambda v: np.mean(v[:, 0]) / np.mean(v[:, 1]) / np.mean(v[:, 2]))
        row["eta_diff_over_se"] = ((row["eta_s"] - row["eta_r"])
                                   / max((row["eta_s_se"] ** 2 + row["eta_r_se"] ** 2) ** 0.5, 1e-300))
        row["sigma_s_rel_dev_max"] = max(abs(r["sigma_s"] / r["sigma_r"] - 1) for r in sel)
        rows.append(row)
    return rows


def read_runs(path):
    """The rows of a _runs.csv file this script wrote, numbers as numbers."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k, v in r.items():
            if k != "set":
                r[k] = int(v) if k == "seed" else float(v)
    return rows


def write_rows(path, rows):
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sets", nargs="+", default=["rep_1e-7", "rep_1e-6"])
    parser.add_argument("--rates", type=float, nargs="+", default=[0.003, 0.01, 0.03, 0.1])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    parser.add_argument("--dt", type=float, default=0.001)
    parser.add_argument("--tau", type=float, default=0.01)
    parser.add_argument("--develop", type=float, default=1.0)
    parser.add_argument("--average", type=float, default=0.3)
    parser.add_argument("--late-rate", action="store_true",
                        help="also continue rate control over as many steps as the stress "
                             "control's two phases: eta_r_late, the rate-controlled viscosity "
                             "at the stress control's averaging window")
    parser.add_argument("--from-runs", metavar="RUNS_CSV",
                        help="run nothing: summarise and chart the realisations of a _runs.csv "
                             "this script wrote (to --out; give the runs' --develop and --average "
                             "for the chart's title)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--workdir", default="/tmp/stress-flow")
    parser.add_argument("--out", default=os.path.join(REPO, "bench", "results", "stress_flow_curve"))
    args = parser.parse_args(argv)
    if args.from_runs:
        runs = read_runs(args.from_runs)
        args.sets = sorted({r["set"] for r in runs}, key=lambda s: args.sets.index(s)
                           if s in args.sets else len(args.sets))
        args.seeds = sorted({r["seed"] for r in runs})
    else:
        os.makedirs(args.workdir, exist_ok=True)
        tasks = sorted(((s, g, seed) for s in args.sets for g in args.rates for seed in args.seeds),
                       key=lambda t: t[1])
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            runs = list(pool.map(lambda t: run_case(*t, args), tasks))
        runs.sort(key=lambda r: (r["set"], r["gdot_r"], r["seed"]))
        write_rows(args.out + "_runs.csv", runs)
    rows = summarise(runs)
    write_rows(args.out + ".csv", rows)
    for r in rows:
        print(r, flush=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for k, s in enumerate(args.sets):
        sel = [r for r in rows if r["set"] == s]
        colour = f"C{k}"
        ax.errorbar([r["sigma_r"] for r in sel], [r["eta_r"] for r in sel],
                    yerr=[r["eta_r_se"] for r in sel], fmt="o-", color=colour, capsize=2,
                    label=f"{s}: rate control, eta(gdot)")
        ax.errorbar([r["sigma_r"] for r in sel], [r["eta_s"] for r in sel],
                    yerr=[r["eta_s_se"] for r in sel], fmt="s--", color=colour, mfc="none",
                    capsize=2, label=f"{s}: stress control, eta(sigma)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("shear stress sigma")
    ax.set_ylabel("viscosity sigma / gdot")
    seeds = " ".join(str(k) for k in args.seeds)
    ax.set_title(f"N 400, phi 0.54, develop {args.develop:g}, average {args.average:g}; "
                 f"seeds {seeds}, mean +- SE", fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out + ".png", dpi=120)


if __name__ == "__main__":
    main()
