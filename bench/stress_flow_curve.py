"""Flow curves eta(sigma) under stress control against eta(gdot) under rate control.

    /usr/bin/python3 bench/stress_flow_curve.py [--sets rep_1e-7 rep_1e-6] [--rates 0.003 0.01 0.03 0.1]
        [--seed 1] [--develop 0.2] [--average 0.3] [--jobs 2]

For each parameter set (potentials/ness_sun.lubcontact) and rate: a packing of
in.packing (N 400, phi 0.54, the seed) is sheared at the rate for a strain of
develop, then its stress is averaged over a strain of average: sigma_r,
eta_r = sigma_r / gdot.  Then fix lubcontact/shear_stress holds sigma_r
(tau 0.01, from the rate gdot) for develop, and its rate is averaged over the
same number of steps: gdot_s, eta_s = sigma_r / gdot_s (and the held stress,
to show it is sigma_r).  The repulsion k_rep is a force that does not scale
with the rate, so eta depends on sigma; without it (set base) eta would not.
Rows to bench/results/stress_flow_curve.csv, the chart (both on one) to
bench/results/stress_flow_curve.png.
"""

import argparse
import concurrent.futures
import csv
import os
import re
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "python"))
from lubcontact import launcher_path  # noqa: E402

DECK = """
variable N index 400
variable out_packing index none
include {repo}/examples/packing/in.packing
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
timestep {dt}
fix move all nve/sphere
pair_style lubcontact
pair_coeff * * {repo}/potentials/ness_sun.lubcontact {set}
compute stress all lubcontact/stress
variable sxy equal c_stress[1][4]
variable half equal 0.5*{gdot}*ly
velocity all ramp vx -${{half}} ${{half}} y $(ylo) $(yhi) units box
fix shear all deform 1 xy erate {gdot} remap v flip yes
thermo 100000
variable ndev equal round({develop}/({gdot}*{dt}))
variable navg equal round({average}/({gdot}*{dt}))
run ${{ndev}}
fix avg all ave/time 1 1 1 v_sxy ave running
run ${{navg}}
variable sr equal $(f_avg)
unfix avg
unfix shear
fix ss all lubcontact/shear_stress ${{sr}} tau {tau} rate0 {gdot}
variable tilt equal f_ss[3]
variable hrate equal f_ss[4]
fix shear all deform 1 xy variable v_tilt v_hrate remap v flip yes
run ${{ndev}}
fix avg all ave/time 1 1 1 f_ss[1] f_ss[5] ave running
run ${{navg}}
print "flow: sigma_r $(v_sr:%.8g) gdot_s $(f_avg[1]:%.8g) sigma_s $(f_avg[2]:%.8g) strain_s $(f_ss[2]:%.8g)"
"""


def run_case(set_name, gdot, args):
    deck = os.path.join(args.workdir, f"in.{set_name}_{gdot:g}")
    with open(deck, "w") as f:
        f.write(DECK.format(repo=REPO, dt=args.dt, gdot=gdot, set=set_name, tau=args.tau,
                            develop=args.develop, average=args.average))
    proc = subprocess.run([launcher_path(), "-in", deck, "-var", "seed", str(args.seed), "-log",
                           deck + ".log", "-screen", "none"], capture_output=True, text=True)
    text = open(deck + ".log").read()
    m = re.search(r"^flow: sigma_r (\S+) gdot_s (\S+) sigma_s (\S+)", text, re.M)
    if not m:
        raise RuntimeError(f"{deck}: no result (exit {proc.returncode}): {text[-500:]}")
    sr, gs, ss = map(float, m.groups())
    return dict(set=set_name, gdot_r=gdot, sigma_r=sr, eta_r=sr / gdot, gdot_s=gs,
                sigma_s=ss, eta_s=sr / gs, eta_s_over_eta_r=(sr / gs) / (sr / gdot))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sets", nargs="+", default=["rep_1e-7", "rep_1e-6"])
    parser.add_argument("--rates", type=float, nargs="+", default=[0.003, 0.01, 0.03, 0.1])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--dt", type=float, default=0.001)
    parser.add_argument("--tau", type=float, default=0.01)
    parser.add_argument("--develop", type=float, default=0.2)
    parser.add_argument("--average", type=float, default=0.3)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--workdir", default="/tmp/stress-flow")
    parser.add_argument("--out", default=os.path.join(REPO, "bench", "results", "stress_flow_curve"))
    args = parser.parse_args(argv)
    os.makedirs(args.workdir, exist_ok=True)
    tasks = sorted(((s, g) for s in args.sets for g in args.rates), key=lambda t: t[1])
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(lambda t: run_case(*t, args), tasks))
    rows.sort(key=lambda r: (r["set"], r["gdot_r"]))
    with open(args.out + ".csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
            print(r, flush=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.8))
    for k, s in enumerate(args.sets):
        sel = [r for r in rows if r["set"] == s]
        colour = f"C{k}"
        ax.plot([r["sigma_r"] for r in sel], [r["eta_r"] for r in sel], "o-", color=colour,
                label=f"{s}: rate control, eta(gdot)")
        ax.plot([r["sigma_r"] for r in sel], [r["eta_s"] for r in sel], "s--", color=colour,
                mfc="none", label=f"{s}: stress control, eta(sigma)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("shear stress sigma")
    ax.set_ylabel("viscosity sigma / gdot")
    ax.set_title(f"N 400, phi 0.54, seed {args.seed}, one realisation", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out + ".png", dpi=120)


if __name__ == "__main__":
    main()
