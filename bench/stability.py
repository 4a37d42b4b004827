"""Where explicit integration fails: the measured critical timestep against the
estimate pair lubcontact prints, for several h_min and k_n.

    /usr/bin/python3 bench/stability.py [--hmin 1e-4 1e-3 1e-2] [--kn 2e3 2e4 2e5]
                                        [--N 200] [--steps 3000] [--tolerance 0.03]

A dense packing (phi 0.54) is sheared to strain 0.2 with the base set so that
contacts and near-contact gaps exist. For each (h_min, k_n), with k_t = 2/7 k_n,
steady shear at rate 0.01 runs `steps` steps from that state at a timestep dt;
a run is stable when it ends without error and with finite thermo output. The
largest stable dt is bracketed from the printed estimate by factors of 2 and
then bisected (geometrically) to the tolerance. Each failing run's outcome is
recorded: caught by the pair style's check (its error text), another LAMMPS
error, or a silent non-finite result (which should never happen).
Writes bench/results/stability.csv and stability.png.
"""

import argparse
import math
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcbench  # noqa: E402
from lubcontact.reversal.protocol import parameter_set  # noqa: E402  (lcbench put python/ on the path)

SET = parameter_set("base")
ETA, HMAX, MU = SET["eta"], SET["h_max"], SET["mu_p"]


def prepare_state(N, path):
    deck = f"""
variable N index {N}
variable phi index 0.54
variable out_packing index none
include {lcbench.PACKING}
{chr(10).join(lcbench.model_lines("lubcontact"))}
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
timestep 0.001
fix move all nve/sphere
fix shear all deform 1 xy erate 0.05 remap v flip yes
velocity all ramp vx $(-0.025*ly) $(0.025*ly) y $(ylo) $(yhi) units box
run 4000
write_data {path}
"""
    lcbench.run_deck(deck, ranks=1)


def trial(data, hmin, kn, dt, steps):
    """Run at dt; returns (outcome, estimate printed, message)."""
    kt = 2.0 / 7.0 * kn
    deck = f"""units lj
atom_style sphere
boundary p p p
comm_modify vel yes
read_data {data}
pair_style lubcontact
pair_coeff * * {ETA} {hmin} {HMAX} {kn} {kt} {MU} 0
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
timestep {dt}
fix move all nve/sphere
fix shear all deform 1 xy erate 0.01 remap v flip yes
thermo_style custom step ke press pxy
thermo {max(steps // 10, 1)}
run {steps}
"""
    try:
        out = lcbench.run_deck(deck, ranks=1, timeout=600)
    except lcbench.RunFailed as failure:
        out = failure.output
        estimate = parse_estimate(out)
        message = str(failure)
        outcome = "caught" if "gone unstable" in message else "error"
        return outcome, estimate, message
    estimate = parse_estimate(out)
    table = re.findall(r"^\s+\d+\s+(\S+)\s+(\S+)\s+(\S+)\s*$", out, re.M)
    finite = all(math.isfinite(float(v)) for row in table for v in row)
    return ("stable" if finite else "silent-nan"), estimate, ""


def parse_estimate(out):
    m = re.search(r"estimated largest stable timestep (\S+)", out)
    return float(m.group(1)) if m else float("nan")


def critical_dt(data, hmin, kn, steps, tolerance):
    """Largest stable dt found, the smallest failing dt, the estimate, and the
    outcome and message of that failing run."""
    _, estimate, _ = trial(data, hmin, kn, 1e-5, 10)
    lo = hi = None
    failure = ("", "")
    runs = 0
    # bracket: double from the estimate while stable, or halve while failing
    dt = estimate
    while (lo is None or hi is None) and runs < 12:
        outcome, _, message = trial(data, hmin, kn, dt, steps)
        runs += 1
        if outcome == "stable":
            lo = dt
            dt = 2.0 * dt if hi is None else dt
        else:
            hi, failure = dt, (outcome, message)
            dt = 0.5 * dt if lo is None else dt
    while lo and hi and hi / lo > 1.0 + tolerance:
        dt = math.sqrt(lo * hi)
        outcome, _, message = trial(data, hmin, kn, dt, steps)
        runs += 1
        if outcome == "stable":
            lo = dt
        else:
            hi, failure = dt, (outcome, message)
    return lo, hi, estimate, failure, runs


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(4.6, 3.6))
    for hmin in sorted({r["h_min"] for r in rows}):
        sel = [r for r in rows if r["h_min"] == hmin]
        line, = ax.plot([r["dt_estimate"] for r in sel], [r["dt_critical"] for r in sel], "o",
                        label=f"h_min {hmin:g}")
        for r in sel:
            ax.annotate(f"k_n {r['k_n']:g}", (r["dt_estimate"], r["dt_critical"]), fontsize=6,
                        xytext=(3, -8), textcoords="offset points", color=line.get_color())
    lims = [min(r["dt_estimate"] for r in rows) / 2, 2 * max(r["dt_critical"] for r in rows)]
    ax.plot(lims, lims, "k:", lw=0.8, label="measured = estimate")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("estimated largest stable dt (printed)")
    ax.set_ylabel("measured critical dt")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {os.path.relpath(path, lcbench.REPO)}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--hmin", type=float, nargs="+", default=[1e-4, 1e-3, 1e-2])
    parser.add_argument("--kn", type=float, nargs="+", default=[2e3, 2e4, 2e5])
    parser.add_argument("--N", type=int, default=200)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--tolerance", type=float, default=0.03)
    args = parser.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "state.data")
        prepare_state(args.N, data)
        for hmin in args.hmin:
            for kn in args.kn:
                lo, hi, estimate, (outcome, message), runs = critical_dt(
                    data, hmin, kn, args.steps, args.tolerance)
                row = dict(h_min=hmin, k_n=kn, dt_estimate=estimate,
                           dt_critical=lo if lo else float("nan"),
                           dt_first_failing=hi if hi else float("nan"),
                           critical_over_estimate=(lo / estimate) if lo else float("nan"),
                           runs=runs, failure=outcome, message=message[:160])
                rows.append(row)
                lcbench.print_row(row)
    lcbench.write_results("stability", rows, argv, f"N {args.N}, phi 0.54, {args.steps} steps "
                          f"of shear at rate 0.01 per trial; eta {ETA}, h_max {HMAX}, mu {MU}, "
                          f"k_t = 2/7 k_n")
    plot(rows, os.path.join(lcbench.RESULTS, "stability.png"))
    return rows


if __name__ == "__main__":
    main()
