"""Time series behind bench/stress_flow_curve.py's two viscosities, to test its estimator.

    /usr/bin/python3 bench/stress_flow_series.py run [--sets rep_1e-6 rep_1e-7] [--rates 0.03]
        [--seeds 1 2 3 4] [--develop 1.0] [--average 0.3] [--long 4.0] [--jobs 1]
    /usr/bin/python3 bench/stress_flow_series.py analyse [same options]

run: for each set, rate and seed, the start of stress_flow_curve.py's deck
(shear at gdot for a strain of develop, then sigma_r = the mean stress over a
strain of average), then two continuations of the same state (the deck run
twice, which is deterministic): (1) fix lubcontact/shear_stress holds sigma_r
(tau 0.01, from the rate gdot) for as many steps as a strain of long at gdot;
(2) rate control at gdot for as many steps.  Each writes its rate (1) or
stress (2) at every step (fix ave/time 1 1 1) to
WORKDIR/<set>_<gdot>_s<seed>_{stress,rate}.series.  The first develop + average
of (1) are the bench's stress-controlled phases (its window is the average
part), those of (2) its --late-rate window.

analyse: from the series (of the seeds given whose runs both ended), per set
and rate, the terms of the brief (see
bench/NOTES.md, 2026-12-22, the flow-curve bias): the window estimators of the
bench, the realisations' mean of the ratio against the ratio of the means
(Jensen: E[1/x] > 1/E[x] by about var(x)/mean(x)^2), the time- against the
strain-weighted mean rate within the windows, and the drift of the windows'
viscosity with the time since the start.  Writes OUT.csv (per set and rate)
and OUT_windows.csv (every window of every series).
"""

import argparse
import collections
import concurrent.futures
import csv
import os
import subprocess
import sys

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "python"))
from lubcontact import launcher_path  # noqa: E402
from stress_decks import DEVELOPED, TO_STRESS_CONTROL  # noqa: E402

START = DEVELOPED + """variable nlong equal round({long}/({gdot}*{dt}))
print "start: sigma_r $(v_sr:%.10g)"
unfix avg
"""

STRESS = TO_STRESS_CONTROL + """fix ts all ave/time 1 1 1 f_ss[1] f_ss[5] file {series}
run ${{nlong}}
"""

RATE = """fix ts all ave/time 1 1 1 v_sxy file {series}
run ${{nlong}}
"""


def series_path(args, set_name, gdot, seed, control):
    return os.path.join(args.workdir, f"{set_name}_{gdot:g}_s{seed}_{control}.series")


def run_one(set_name, gdot, seed, control, args):
    series = series_path(args, set_name, gdot, seed, control)
    deck = series[:-len(".series")] + ".in"
    tail = STRESS if control == "stress" else RATE
    with open(deck, "w") as f:
        f.write((START + tail).format(repo=REPO, dt=args.dt, gdot=gdot, set=set_name, tau=args.tau,
                                      develop=args.develop, average=args.average, long=args.long,
                                      series=series))
    proc = subprocess.run([launcher_path(), "-in", deck, "-var", "seed", str(seed), "-log",
                           deck + ".log", "-screen", "none"], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{deck}: exit {proc.returncode}: {open(deck + '.log').read()[-500:]}")
    print(f"done {deck}", flush=True)
    return series


def read_series(path):
    """(step, columns...) of a fix ave/time file."""
    return np.loadtxt(path, comments="#", ndmin=2)


def sigma_r_of(args, set_name, gdot, seed, control):
    log = series_path(args, set_name, gdot, seed, control)[:-len(".series")] + ".in.log"
    for line in open(log):
        if line.startswith("start: sigma_r"):
            return float(line.split()[2])
    raise RuntimeError(f"{log}: no sigma_r")


def windows(args, set_name, gdot, seed):
    """The windows of navg steps (a strain of average at gdot) of the two series, placed
    as the bench places its window (from step ndev after the switch on), j = 0 the
    bench's, negative j before it: dicts with the control, j, the window's viscosity
    and, under stress control, the time- and strain-weighted mean rates."""
    sigma_r = sigma_r_of(args, set_name, gdot, seed, "stress")
    ndev = int(round(args.develop / (gdot * args.dt)))
    navg = int(round(args.average / (gdot * args.dt)))
    out = []
    for control in ("stress", "rate"):
        data = read_series(series_path(args, set_name, gdot, seed, control))
        j = -(ndev // navg)
        while ndev + (j + 1) * navg <= len(data):
            a, b = ndev + j * navg, ndev + (j + 1) * navg
            w = dict(set=set_name, gdot_r=gdot, seed=seed, control=control, j=j, sigma_r=sigma_r)
            if control == "stress":
                rate = data[a:b, 1]
                w.update(gdot_t=float(np.mean(rate)),                      # strain / time
                         gdot_strain_weighted=float(np.mean(rate ** 2) / np.mean(rate)),
                         held=float(np.mean(data[a:b, 2])), eta=sigma_r / float(np.mean(rate)),
                         eta_mean_in_time=float(np.mean(sigma_r / rate)))
            else:
                w.update(sigma=float(np.mean(data[a:b, 1])), eta=float(np.mean(data[a:b, 1])) / gdot)
            out.append(w)
            j += 1
    return out


def analyse(args):
    rows, allw = [], []
    for set_name in args.sets:
        for gdot in args.rates:
            # the seeds of args.seeds whose two series are there (and complete: their logs
            # say the run ended)
            seeds = [seed for seed in args.seeds if all(
                "Total wall time" in open(log).read() for log in
                (series_path(args, set_name, gdot, seed, c)[:-len(".series")] + ".in.log"
                 for c in ("stress", "rate")) if os.path.exists(log)) and all(
                os.path.exists(series_path(args, set_name, gdot, seed, c)[:-len(".series")] + ".in.log")
                for c in ("stress", "rate"))]
            if len(seeds) < 2:
                print(f"{set_name} {gdot:g}: fewer than 2 seeds with both series; left out")
                continue
            per_seed = {seed: windows(args, set_name, gdot, seed) for seed in seeds}
            for w in per_seed.values():
                allw += w
            rows.append(terms(set_name, gdot, per_seed, args))
    write(args.out + "_windows.csv", allw)
    write(args.out + ".csv", rows)
    for r in rows:
        print({k: (round(v, 4) if isinstance(v, float) else v) for k, v in r.items()})


def jackknife_se(values, estimator):
    """The jackknife standard error of estimator(values) over the realisations."""
    n = len(values)
    loo = np.array([estimator(np.delete(values, i, axis=0)) for i in range(n)])
    return float(np.sqrt((n - 1) / n * np.sum((loo - loo.mean()) ** 2)))


def terms(set_name, gdot, per_seed, args):
    """The bench's estimators and the brief's three candidate biases, for one set and rate:
    x_i = gdot_s,i / gdot, the bench's window's rate of realisation i; the bench's
    eta_s/eta_r is mean(1/x) (mean of ratios), the ratio of means 1/mean(x)."""
    seeds = sorted(per_seed)
    st = {s: {w["j"]: w for w in per_seed[s] if w["control"] == "stress"} for s in seeds}
    ra = {s: {w["j"]: w for w in per_seed[s] if w["control"] == "rate"} for s in seeds}
    sig = np.array([st[s][0]["sigma_r"] for s in seeds])
    x = np.array([st[s][0]["gdot_t"] for s in seeds]) / gdot
    late = np.array([ra[s][0]["eta"] for s in seeds])
    row = dict(set=set_name, gdot_r=gdot, n=len(seeds),
               bench_mean_of_ratios=float(np.mean(1 / x)),
               ratio_of_means=float(1 / np.mean(x)),
               ratio_of_means_se=jackknife_se(x, lambda v: 1 / np.mean(v)),
               jensen_cv2=float(np.var(x, ddof=1) / np.mean(x) ** 2),
               bench_late_mean_of_ratios=float(np.mean(sig / (gdot * x) / late)),
               late_ratio_of_means=float(np.mean(sig) / np.mean(gdot * x) / np.mean(late)),
               late_ratio_of_means_se=jackknife_se(
                   np.column_stack([sig, x, late]),
                   lambda v: np.mean(v[:, 0]) / np.mean(gdot * v[:, 1]) / np.mean(v[:, 2])))
    # every window from the bench's on (j >= 0): their spread, the weighting terms
    js = sorted(set.intersection(*(set(j for j in st[s] if j >= 0) for s in seeds)))
    jr = sorted(set.intersection(*(set(j for j in ra[s] if j >= 0) for s in seeds)))
    win = [st[s][j] for s in seeds for j in js]
    # one window's viscosity over its realisation's pooled one (sigma_r / mean rate):
    # the bias of a single window's sigma/gdot_s as an estimate of the long-run one
    pooled_rate = {s: np.mean([st[s][j]["gdot_t"] for j in js]) for s in seeds}
    row["windows_per_seed"] = len(js)
    row["window_cv2_rate"] = float(np.mean([np.var([st[s][j]["gdot_t"] for j in js], ddof=1)
                                            / pooled_rate[s] ** 2 for s in seeds]))
    row["window_eta_over_pooled"] = float(np.mean([pooled_rate[s] / st[s][j]["gdot_t"]
                                                   for s in seeds for j in js]))
    row["strain_over_time_weighted_rate"] = float(np.mean([w["gdot_strain_weighted"] / w["gdot_t"]
                                                           for w in win]))
    row["time_mean_eta_over_eta"] = float(np.mean([w["eta_mean_in_time"] / w["eta"] for w in win]))
    row["held_over_target_max_dev"] = float(max(abs(w["held"] / w["sigma_r"] - 1) for w in win))
    # long-run viscosities per realisation (all windows j >= 0), then over the realisations
    eta_s = np.array([st[s][0]["sigma_r"] / pooled_rate[s] for s in seeds])
    eta_r = np.array([np.mean([ra[s][j]["eta"] for j in jr]) for s in seeds])
    pair = np.column_stack([eta_s, eta_r])
    row["eta_s_long"] = float(np.mean(eta_s))
    row["eta_s_long_se"] = float(np.std(eta_s, ddof=1) / np.sqrt(len(seeds)))
    row["eta_r_long"] = float(np.mean(eta_r))
    row["eta_r_long_se"] = float(np.std(eta_r, ddof=1) / np.sqrt(len(seeds)))
    row["long_ratio_of_means"] = float(np.mean(eta_s) / np.mean(eta_r))
    row["long_ratio_of_means_se"] = jackknife_se(pair, lambda v: np.mean(v[:, 0]) / np.mean(v[:, 1]))
    row["long_mean_of_ratios"] = float(np.mean(eta_s / eta_r))
    # the transient: the rate control's own window (strain develop to develop + average
    # from rest, the bench's eta_r) against its long-run viscosity
    start = np.array([st[s][0]["sigma_r"] / gdot for s in seeds])
    row["eta_r_bench_window"] = float(np.mean(start))
    row["eta_r_long_over_bench_window"] = float(np.mean(eta_r) / np.mean(start))
    row["eta_r_long_over_bench_window_se"] = jackknife_se(
        np.column_stack([eta_r, start]), lambda v: np.mean(v[:, 0]) / np.mean(v[:, 1]))
    # drift: the slope of each realisation's window viscosities against the strain
    # (j * average) from the switch on, over its long-run viscosity; mean and SE
    for name, ctl in (("s", st), ("r", ra)):
        slopes = []
        for s in seeds:
            jj = np.array(sorted(ctl[s]), dtype=float)
            eta = np.array([ctl[s][j]["eta"] for j in sorted(ctl[s])])
            slopes.append(np.polyfit(jj * args.average, eta, 1)[0] / np.mean(eta))
        row[f"drift_{name}_per_strain"] = float(np.mean(slopes))
        row[f"drift_{name}_per_strain_se"] = float(np.std(slopes, ddof=1) / np.sqrt(len(seeds)))
    # each window's viscosity, ratio of means over the realisations, by j
    row["eta_s_by_window"] = " ".join(
        f"{np.mean([st[s][j]['sigma_r'] for s in seeds]) / np.mean([st[s][j]['gdot_t'] for s in seeds]):.3f}"
        for j in sorted(set.intersection(*(set(st[s]) for s in seeds))))
    row["eta_r_by_window"] = " ".join(f"{np.mean([ra[s][j]['eta'] for s in seeds]):.3f}"
                                      for j in sorted(set.intersection(*(set(ra[s]) for s in seeds))))
    return row


def write(path, rows):
    names = []
    for r in rows:
        names += [k for k in r if k not in names]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=names)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("what", choices=["run", "analyse"])
    parser.add_argument("--sets", nargs="+", default=["rep_1e-6", "rep_1e-7"])
    parser.add_argument("--rates", type=float, nargs="+", default=[0.03])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    parser.add_argument("--dt", type=float, default=0.001)
    parser.add_argument("--tau", type=float, default=0.01)
    parser.add_argument("--develop", type=float, default=1.0)
    parser.add_argument("--average", type=float, default=0.3)
    parser.add_argument("--long", type=float, default=4.0,
                        help="the continuations' length, as a strain at gdot")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--workdir", default="/tmp/stress-flow-series")
    parser.add_argument("--out", default=os.path.join(REPO, "bench", "results", "stress_flow_series"))
    args = parser.parse_args(argv)
    os.makedirs(args.workdir, exist_ok=True)
    if args.what == "run":
        tasks = [(s, g, seed, c) for g in args.rates for s in args.sets for seed in args.seeds
                 for c in ("stress", "rate")]
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            list(pool.map(lambda t: run_one(*t, args), tasks))
    else:
        analyse(args)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
