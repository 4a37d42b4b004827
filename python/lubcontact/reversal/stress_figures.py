"""Rate against stress control of the reversal (fix lubcontact/shear_stress).

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal.stress_figures RATE_DIR STRESS_DIR OUT
        [--upto STRAIN]

RATE_DIR and STRESS_DIR hold the realisations r<seed>.dat of in.reversal
with -var control rate and stress, the same seeds (so the same packings and
an identical phase 1; e.g. the gdot_<rate> folders the driver's --control
rate|stress writes).  For each realisation, after reversal:

- rate control: sigma_ss / sigma(strain), sigma_ss its phase 1's steady
  stress (the mean of s over the second half of phase 1's rate-controlled
  points, which is the stress-controlled run's default target);
- stress control: gdot(strain) / gdot_ss, gdot_ss the mean rate of its
  stress-controlled pre-shear (the phase 1 points past pre_strain).

In the Stokes limit with rate-independent contacts the two are equal at
every strain.  Both are interpolated (in log strain) onto the rate-controlled
run's strains (up to --upto; a run whose points end before the last of them
is an error naming it and the --upto it reaches), then averaged over the
realisations with standard errors;
Z_c, Z_hmin and A_xy likewise.  Writes OUT/stokes_check.csv and
OUT/stress_control_rate.png (the rate after reversal over its steady value
against strain, with the rate control's sigma_ss/sigma) and prints a summary.
"""

import argparse
import csv
import glob
import os
import re

import numpy as np

from .. import analysis

MICRO = ("Zc", "Zhmin", "A_xy")


def realisations(folder, upto=None):
    """{seed: table} of the r<seed>.dat in folder whose run finished (its log says so),
    or, with upto, whose points after reversal reach the strain upto (a run cut short)."""
    from .runner import finished
    out = {}
    for path in glob.glob(os.path.join(folder, "r*.dat")):
        m = re.match(r"r(\d+)\.dat$", os.path.basename(path))
        if not m:
            continue
        if finished(folder, int(m.group(1))):
            out[int(m.group(1))] = analysis.read_table(path)
        elif upto is not None:
            table = analysis.read_table(path)
            strain = table["strain"][table["phase"] == 3]
            if strain.size and strain.max() >= upto * 0.999:
                out[int(m.group(1))] = table
    return out


def steady_stress(table, pre_rows=None):
    """Mean s over the second half of phase 1's first pre_rows points (all of phase 1 if None)."""
    s = table["s"][table["phase"] == 1]
    if pre_rows is not None:
        s = s[:pre_rows]
    return float(np.mean(s[len(s) // 2:]))


def reversed_curve(table, column):
    rev = table["phase"] == 3
    strain = table["strain"][rev]
    keep = strain > 0
    return strain[keep], table[column][rev][keep]


def on_grid(strain, values, grid):
    return np.interp(np.log(grid), np.log(strain), values)


def compare(rate_dir, stress_dir, upto=None):
    """Per-strain means and standard errors of both controls (see the module's doc);
    with upto, runs cut short after that strain count, and strains past it are dropped."""
    rate_runs, stress_runs = realisations(rate_dir, upto), realisations(stress_dir, upto)
    seeds = sorted(set(rate_runs) & set(stress_runs))
    if len(seeds) < 2:
        raise SystemExit(f"stress_figures: fewer than 2 seeds in both {rate_dir} and {stress_dir}")
    grid = reversed_curve(rate_runs[seeds[0]], "s")[0]
    if upto is not None:
        grid = grid[grid <= upto * 1.001]
    curves = {"rate": [], "stress": []}
    micro = {c: {"rate": [], "stress": []} for c in MICRO}
    for seed in seeds:
        r, s = rate_runs[seed], stress_runs[seed]
        for control, t in (("rate", r), ("stress", s)):
            reached = reversed_curve(t, "s")[0].max()
            if reached < grid[-1] * 0.999:     # interpolation would hold its last value
                raise SystemExit(f"stress_figures: the {control}-controlled run of seed {seed} "
                                 f"ends at strain {reached:g} after reversal, before the "
                                 f"comparison's last strain {grid[-1]:g}; give --upto {reached:g} "
                                 f"or less")
        npre = int(np.sum(r["phase"] == 1))    # the rate-controlled points of phase 1
        sigma_ss = steady_stress(r)
        strain, sigma = reversed_curve(r, "s")
        curves["rate"].append(on_grid(strain, sigma_ss / sigma, grid))
        p1 = s["phase"] == 1
        gdot_ss = float(np.mean(s["rate"][p1][npre:]))
        strain, rate = reversed_curve(s, "rate")
        curves["stress"].append(on_grid(strain, rate / gdot_ss, grid))
        for c in MICRO:
            for control, t in (("rate", r), ("stress", s)):
                st, v = reversed_curve(t, c)
                micro[c][control].append(on_grid(st, v, grid))

    def stats(rows):
        a = np.array(rows)
        return a.mean(axis=0), a.std(axis=0, ddof=1) / np.sqrt(len(a))
    result = dict(strain=grid, seeds=seeds)
    for control in ("rate", "stress"):
        result[control] = stats(curves[control])
        for c in MICRO:
            result[f"{c}_{control}"] = stats(micro[c][control])
    return result


def write_csv(result, path):
    names = ["strain", "rate_sigma_ss_over_sigma", "rate_se", "stress_gdot_over_gdot_ss",
             "stress_se", "z"]
    for c in MICRO:
        names += [f"{c}_rate", f"{c}_rate_se", f"{c}_stress", f"{c}_stress_se", f"{c}_z"]
    rows = []
    for k, strain in enumerate(result["strain"]):
        (mr, er), (ms, es) = result["rate"], result["stress"]
        row = [strain, mr[k], er[k], ms[k], es[k], (ms[k] - mr[k]) / np.hypot(er[k], es[k])]
        for c in MICRO:
            (a, ea), (b, eb) = result[f"{c}_rate"], result[f"{c}_stress"]
            row += [a[k], ea[k], b[k], eb[k], (b[k] - a[k]) / max(np.hypot(ea[k], eb[k]), 1e-300)]
        rows.append(row)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in rows:
            w.writerow([f"{v:.6g}" for v in row])
    return rows


def summary(result, lo=1e-4, hi=1.0):
    """Lines saying how many logged strains in [lo, hi] agree within 1 and 2 SE."""
    strain = result["strain"]
    sel = (strain >= lo * 0.999) & (strain <= hi * 1.001)
    lines = [f"realisations: {len(result['seeds'])} (seeds {result['seeds']}); "
             f"{int(sel.sum())} logged strains in [{lo:g}, {hi:g}]"]
    for name, (a, ea), (b, eb) in [("gdot/gdot_ss vs sigma_ss/sigma", result["rate"], result["stress"])] + \
            [(c, result[f"{c}_rate"], result[f"{c}_stress"]) for c in MICRO]:
        z = np.abs(b - a)[sel] / np.maximum(np.hypot(ea, eb)[sel], 1e-300)
        lines.append(f"{name}: within 1 SE at {int(np.sum(z <= 1))}, within 2 SE at "
                     f"{int(np.sum(z <= 2))} of {int(sel.sum())}; largest |diff|/SE {z.max():.2f} "
                     f"at strain {strain[sel][np.argmax(z)]:.3g}")
    return lines


def draw(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    strain = result["strain"]
    fig, axes = plt.subplots(1, 1 + len(MICRO), figsize=(4.2 * (1 + len(MICRO)), 3.6))
    (mr, er), (ms, es) = result["rate"], result["stress"]
    ax = axes[0]
    ax.fill_between(strain, mr - er, mr + er, color="tab:blue", alpha=0.3, lw=0)
    ax.plot(strain, mr, color="tab:blue", label=r"rate control: $\sigma_{ss}/\sigma$")
    ax.fill_between(strain, ms - es, ms + es, color="tab:red", alpha=0.3, lw=0)
    ax.plot(strain, ms, color="tab:red", ls="--",
            label=r"stress control: $\dot\gamma/\dot\gamma_{ss}$")
    ax.set_xscale("log")
    ax.set_xlabel("strain after reversal")
    ax.set_ylabel("rate after reversal / steady rate")
    ax.legend(fontsize=8)
    for ax, c in zip(axes[1:], MICRO):
        for control, colour, ls in (("rate", "tab:blue", "-"), ("stress", "tab:red", "--")):
            m, e = result[f"{c}_{control}"]
            ax.fill_between(strain, m - e, m + e, color=colour, alpha=0.3, lw=0)
            ax.plot(strain, m, color=colour, ls=ls, label=f"{control} control")
        ax.set_xscale("log")
        ax.set_xlabel("strain after reversal")
        ax.set_ylabel(c)
    axes[1].legend(fontsize=8)
    fig.suptitle(f"{len(result['seeds'])} realisations, mean ± standard error", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def rate_figure(tables_by_label, pre_rows, path):
    """The driver's figure under --control stress: gdot/gdot_ss after reversal
    against strain, mean and standard error over each case's realisations;
    tables_by_label {label: [tables]}, pre_rows the rate-controlled points of
    phase 1 (npoints), gdot_ss the mean rate of the points after them."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for k, (label, tables) in enumerate(tables_by_label.items()):
        grid = reversed_curve(tables[0], "rate")[0]
        rows = []
        for t in tables:
            gdot_ss = float(np.mean(t["rate"][t["phase"] == 1][pre_rows:]))
            strain, rate = reversed_curve(t, "rate")
            rows.append(on_grid(strain, rate / gdot_ss, grid))
        a = np.array(rows)
        m = a.mean(axis=0)
        e = a.std(axis=0, ddof=1) / np.sqrt(len(a)) if len(a) > 1 else np.zeros_like(m)
        ax.fill_between(grid, m - e, m + e, color=f"C{k}", alpha=0.3, lw=0)
        ax.plot(grid, m, color=f"C{k}", label=f"{label} ({len(a)} realisations)")
    ax.set_xscale("log")
    ax.set_xlabel("strain after reversal")
    ax.set_ylabel(r"$\dot\gamma / \dot\gamma_{ss}$ (stress control)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("rate_dir")
    parser.add_argument("stress_dir")
    parser.add_argument("out")
    parser.add_argument("--upto", type=float, default=None,
                        help="compare to this strain after reversal only, and read the runs "
                             "that reached it although they did not finish")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    result = compare(args.rate_dir, args.stress_dir, args.upto)
    write_csv(result, os.path.join(args.out, "stokes_check.csv"))
    draw(result, os.path.join(args.out, "stress_control_rate.png"))
    print("\n".join(summary(result) if args.upto is None else summary(result, hi=args.upto)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
