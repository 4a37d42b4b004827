"""Accuracy against cost: one setting varied at a time through the shear-reversal
protocol (examples/reversal/in.reversal), error against the sweep's most
resolved run, plotted against wall time per unit strain.

    /usr/bin/python3 bench/accuracy.py [--N 200] [--seeds 1 2] [--jobs 2] [--only dt St ...]

Each run is the whole protocol at small scale (pre-shear 1.5, rest 0.5,
reversed 0.6, in units of gdot t); from it come
  steady shear   relative viscosity eta_r = sigma_xy / (eta gdot), contact share
                 sigma^c_xy / sigma_xy and Z_c, averaged over the second half
                 of the pre-shear;
  the transient  sigma^l_xy (over the steady sigma_xy) at strain 1e-4 after
                 reversal and its mean over strains 3e-4 to 1e-2 (the plateau),
                 depth and strain of the total-stress minimum.
The sweeps, around the base (dt 1e-3, St 0.1, k_n 2e4, h_max 0.05, full):
  dt     5e-4 .. 3e-3 (up to failure)           reference: the smallest
  St     0.1, 0.03, 0.01, 0.0015 (gdot = St / 10 here)
                                                reference: the smallest
  ramp   St 0.1, 0.03 with the rate after reversal following the strain
         (in.reversal ramp yes)                 reference: the St sweep's
  kn     2e3 .. 2e5, dt = 1e-3 sqrt(2e4 / k_n) (at most 2e-3), k_t = 2/7 k_n
                                                reference: the stiffest
  hmax   0.05, 0.1                              reference: 0.1
  level  squeeze only, full                     reference: full
Errors are relative, per metric (strains compared in log), and each run's
steady and transient errors are the means of their metrics' errors. Seeds are
averaged before comparing. Runs go `jobs` at a time; the cost is the wall time
of one run (one core) per unit of gdot t, rest included. With --only, the
other sweeps' rows of the results files are kept.
Writes bench/results/accuracy.csv, accuracy_runs.csv and accuracy.png.
"""

import argparse
import concurrent.futures
import csv
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcbench  # noqa: E402

from lubcontact import analysis  # noqa: E402  (lcbench put python/ on the path)
from lubcontact.reversal.measure import measurements  # noqa: E402
from lubcontact.reversal.protocol import parameter_set, shear_rate  # noqa: E402

DECK_DIR = os.path.join(lcbench.REPO, "examples", "reversal")
PROTOCOL = dict(pre_strain=1.5, rest_strain=0.5, post_strain=0.6, npoints=20, per_decade=5)
SET = parameter_set("base")    # eta, h_min and mu_p of every run
BASE = dict(dt=1e-3, St=0.1, kn=2e4, hmax=0.05, level="full", ramp=False)


def kn_dt(kn):
    return min(2e-3, 1e-3 * math.sqrt(2e4 / kn))


# ramp: the St of runs whose rate after reversal follows the strain (in.reversal
# ramp yes), against the St sweep's converged uniform run
SWEEPS = {
    "dt": dict(values=[5e-4, 1e-3, 2e-3, 2.5e-3, 3e-3], reference=5e-4),
    "St": dict(values=[0.1, 0.03, 0.01, 0.0015], reference=0.0015),
    "ramp": dict(values=[0.1, 0.03], reference=("St", 0.0015)),
    "kn": dict(values=[2e3, 6e3, 2e4, 6e4, 2e5], reference=2e5),
    "hmax": dict(values=[0.05, 0.1], reference=0.1),
    "level": dict(values=["squeeze", "full"], reference="full"),
}


def settings_of(sweep, value):
    s = dict(BASE)
    if sweep == "ramp":
        s.update(St=value, ramp=True)
    else:
        s[sweep] = value
    if sweep == "kn":
        s["dt"] = kn_dt(value)
    return s


def reference_settings(sweep):
    """The settings a sweep's errors are taken against."""
    ref = SWEEPS[sweep]["reference"]
    return settings_of(*ref) if isinstance(ref, tuple) else settings_of(sweep, ref)


def key_of(s):
    return (f"dt{s['dt']:g}_St{s['St']:g}_kn{s['kn']:g}_hmax{s['hmax']:g}_{s['level']}"
            + ("_ramp" if s["ramp"] else ""))


def run_protocol(s, N, seed, workdir):
    """One run; returns (metrics dict or None when it failed, wall seconds, message)."""
    key = key_of(s)
    params = os.path.join(workdir, f"{key}.lubcontact")
    kt = 2.0 / 7.0 * s["kn"]
    with open(params, "w") as f:
        f.write("# eta h_min h_max k_n k_t mu_p k_rep (bench/accuracy.py)\n"
                f"bench {SET['eta']} {SET['h_min']} {s['hmax']} {s['kn']} {kt} {SET['mu_p']} 0.0\n")
    # the deck's pair_style line, with the sweep's lubrication level
    with open(os.path.join(DECK_DIR, "in.reversal")) as f:
        deck = f.read()
    deck, count = re.subn(r"^pair_style\s+lubcontact\s*$",
                          f"pair_style lubcontact lubrication {s['level']}", deck, flags=re.M)
    if count != 1:
        raise RuntimeError("examples/reversal/in.reversal: no plain 'pair_style lubcontact' line")
    deck_path = os.path.join(DECK_DIR, f".bench-{key}-s{seed}.reversal")
    with open(deck_path, "w") as f:
        f.write(deck)
    out = os.path.join(workdir, f"{key}_s{seed}.dat")
    variables = dict(PROTOCOL, N=N, seed=seed, gdot=shear_rate(s["St"]), dt=s["dt"], params=params,
                     set="bench", out=out, pdf_prefix=os.path.join(workdir, f"pdf_{key}_s{seed}"),
                     ramp="yes" if s["ramp"] else "no")
    args = [lcbench.launcher(), "-in", deck_path, "-log", "none", "-screen", "none", "-nocite"]
    for k, v in variables.items():
        args += ["-var", k, str(v)]
    start = time.time()
    try:
        proc = subprocess.run(args, cwd=DECK_DIR, env=lcbench.ENV, capture_output=True, text=True)
    finally:
        os.remove(deck_path)
    wall = time.time() - start
    text = proc.stdout + proc.stderr
    if proc.returncode != 0 or "ERROR" in text:
        message = next((l for l in text.splitlines() if "ERROR" in l), f"exit {proc.returncode}")
        return None, wall, message.strip()
    return metrics(analysis.read_table(out), shear_rate(s["St"])), wall, ""


def metrics(table, gdot):
    """A run's metrics, from the driver's measurement of a realisation; sigma^l over
    the steady sigma (not sigma^l), the minimum of sigma from strain 1e-3 on."""
    m = measurements(table, rate=gdot)
    return dict(eta_r=m["eta_r"], contact_share=m["contact_share"], Zc=m["Zc_steady"],
                early_l=m["s_l_at_1e-4"] / m["s_bar"], plateau_l=m["s_l_plateau"] / m["s_bar"],
                min_s=m["s_min_share"], min_s_strain=m["s_min_strain"])


STEADY = ("eta_r", "contact_share", "Zc")
TRANSIENT = ("early_l", "plateau_l", "min_s", "min_s_strain")


def relative_error(metric, value, reference):
    if metric.endswith("_strain"):
        return abs(math.log(value / reference))
    return abs(value - reference) / abs(reference)


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, which in zip(axes, ("steady_error", "transient_error")):
        for sweep in SWEEPS:
            sel = [r for r in rows if r["sweep"] == sweep and not r["is_reference"]
                   and r["failed"] == 0]
            if not sel:
                continue
            line, = ax.plot([r["wall_s_per_strain"] for r in sel], [r[which] for r in sel], "o",
                            label=sweep)
            for r in sel:
                ax.annotate(str(r["value"]), (r["wall_s_per_strain"], r[which]), fontsize=6,
                            xytext=(3, 2), textcoords="offset points", color=line.get_color())
        front = pareto([r for r in rows if r["failed"] == 0 and not r["is_reference"]], which)
        ax.plot([r["wall_s_per_strain"] for r in front], [r[which] for r in front], "k--", lw=0.8,
                label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall seconds per unit strain (one core)")
        ax.set_ylabel(which.replace("_", " ") + " (relative)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {os.path.relpath(path, lcbench.REPO)}")


def pareto(rows, which):
    """Runs no other run beats in both cost and error, by increasing cost."""
    front, best = [], math.inf
    for r in sorted(rows, key=lambda r: r["wall_s_per_strain"]):
        if r[which] < best:
            front.append(r)
            best = r[which]
    return front


def kept_rows(name, replaced, column):
    """Rows of bench/results/NAME.csv whose column is not among the replaced, as numbers."""
    path = os.path.join(lcbench.RESULTS, f"{name}.csv")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))

    def number(text):
        try:
            return int(text)
        except ValueError:
            try:
                return float(text)
            except ValueError:
                return text
    return [{k: number(v) for k, v in r.items()} for r in rows if r[column] not in replaced]


def same_columns(rows):
    names = list(dict.fromkeys(k for r in rows for k in r))
    return [{k: r.get(k, float("nan")) for k in names} for r in rows]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--N", type=int, default=200)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--only", nargs="+", choices=sorted(SWEEPS), default=list(SWEEPS))
    args = parser.parse_args(argv)
    workdir = os.path.join(lcbench.RESULTS, "accuracy-runs")
    os.makedirs(workdir, exist_ok=True)
    runs = {}    # key -> settings; shared settings (the base) run once
    for sweep in args.only:
        for s in [settings_of(sweep, v) for v in SWEEPS[sweep]["values"]] + \
                [reference_settings(sweep)]:
            runs[key_of(s)] = s
    tasks = [(key, seed) for key in runs for seed in args.seeds]
    # most expensive first, so the pool ends evenly
    tasks.sort(key=lambda t: -1.0 / (runs[t[0]]["dt"] * runs[t[0]]["St"] *
                                      (10.0 if runs[t[0]]["ramp"] else 1.0)))
    results = {}
    t0 = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_protocol, runs[key], args.N, seed, workdir): (key, seed)
                   for key, seed in tasks}
        for n, future in enumerate(concurrent.futures.as_completed(futures), 1):
            key, seed = futures[future]
            results[key, seed] = future.result()
            m, wall, message = results[key, seed]
            print(f"accuracy: {n}/{len(tasks)} {key} seed {seed}: {wall:.0f} s"
                  f"{' FAILED ' + message[:120] if m is None else ''} "
                  f"({time.time() - t0:.0f} s elapsed)", flush=True)

    total_strain = PROTOCOL["pre_strain"] + PROTOCOL["rest_strain"] + PROTOCOL["post_strain"]
    run_rows, averaged = [], {}
    for key in runs:
        per_seed = [results[key, seed] for seed in args.seeds]
        for seed, (m, wall, message) in zip(args.seeds, per_seed):
            run_rows.append(dict(key=key, seed=seed, wall_s=wall, failed=int(m is None),
                                 message=message[:160], **(m or {})))
        ok = [m for m, _, _ in per_seed if m is not None]
        averaged[key] = (None if len(ok) < len(per_seed) else
                         {k: float(np.mean([m[k] for m in ok])) for k in ok[0]},
                         float(np.median([w for _, w, _ in per_seed])) / total_strain)
    rows = []
    for sweep in args.only:
        ref = averaged[key_of(reference_settings(sweep))][0]
        for value in SWEEPS[sweep]["values"]:
            s = settings_of(sweep, value)
            m, cost = averaged[key_of(s)]
            row = dict(sweep=sweep, value=value, dt=s["dt"], St=s["St"], kn=s["kn"],
                       hmax=s["hmax"], level=s["level"], ramp=int(s["ramp"]),
                       wall_s_per_strain=cost,
                       failed=int(m is None), is_reference=int(value == SWEEPS[sweep]["reference"]))
            if m is not None and ref is not None:
                errors = {k: relative_error(k, m[k], ref[k]) for k in STEADY + TRANSIENT}
                row.update({k: m[k] for k in STEADY + TRANSIENT})
                row.update({f"err_{k}": e for k, e in errors.items()})
                row["steady_error"] = float(np.mean([errors[k] for k in STEADY]))
                row["transient_error"] = float(np.mean([errors[k] for k in TRANSIENT]))
            rows.append(row)
            lcbench.print_row(row)
    note = f"N {args.N}, phi 0.54, seeds {args.seeds}, protocol {PROTOCOL}; base {BASE}"
    # rows of failed runs lack the metric columns: give every row every column
    run_rows, rows = same_columns(run_rows), same_columns(rows)
    if set(args.only) != set(SWEEPS):    # keep the rows of the sweeps not rerun
        run_rows = kept_rows("accuracy_runs", {k for k in runs}, "key") + run_rows
        rows = kept_rows("accuracy", set(args.only), "sweep") + rows
        run_rows, rows = same_columns(run_rows), same_columns(rows)
    lcbench.write_results("accuracy_runs", run_rows, argv, note)
    lcbench.write_results("accuracy", rows, argv, note)
    plottable = [r for r in rows if not math.isnan(r.get("steady_error", float("nan")))]
    plot(plottable, os.path.join(lcbench.RESULTS, "accuracy.png"))
    return rows


if __name__ == "__main__":
    main()
