"""Settling and stability of fix lubcontact/shear_stress, measured.

    /usr/bin/python3 bench/stress_control.py [--taus 0.001 0.002 0.005 0.01 0.02] [--seeds 1 2]
        [--gdot 0.01] [--dt 0.001] [--cycles 8] [--hold 2000] [--jobs 2] [--reuse]

For each seed: a packing of in.packing (N 400, phi 0.54) is sheared at the rate
gdot for a strain of 1 (pair lubcontact, set base), and its steady stress s is
the mean over the second half.  Then for each tau the fix holds s for 10000
steps and steps the target between s and 1.2 s every hold steps, cycles times
up and down.  Per step it writes the fix's rate, stress and target.  The
step-to-step stress of N 400 fluctuates by more than the step, so the
settling is that of the rate, the controller's output: its responses to the
up- and down-steps, each scaled by the step of its mean value, are averaged
over cycles and seeds, and the settling time is the first time after which
the mean response stays within 1 % of the new rate (time, and strain: time
times the mean rate); the stress's settling is likewise that of its mean
response, to within 1 % of the new target; the overshoot is the largest excess of the mean
response over 1; the held stress the mean stress of each hold over its
target; an oscillation shows as a lag-1 autocorrelation of the rate's step
changes near -1.  A tau the fix refuses, or a run it stops as
unstable, is reported as such.  Rows go to bench/results/stress_control.csv.
"""

import argparse
import concurrent.futures
import csv
import os
import subprocess
import sys

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "python"))
from lubcontact import launcher_path  # noqa: E402
from stress_decks import SHEARED_PACKING  # noqa: E402

DECK = SHEARED_PACKING + """thermo 10000
variable npre equal round(1.0/({gdot}*{dt}))
variable nhalf equal round(v_npre/2)
run ${{nhalf}}
fix avg all ave/time 1 1 1 v_sxy ave running
run ${{nhalf}}
variable s0 equal $(f_avg)
unfix avg
unfix shear
variable target equal ${{s0}}
fix ss all lubcontact/shear_stress v_target tau {tau} rate0 {gdot}
variable tilt equal f_ss[3]
variable hrate equal f_ss[4]
fix shear all deform 1 xy variable v_tilt v_hrate remap v flip yes
run 10000
variable t0 equal $(step)
variable target equal ${{s0}}*(1+0.2*(((step-${{t0}})/{hold})%2>=1))
fix out all ave/time 1 1 1 f_ss[1] f_ss[5] f_ss[6] file {out}
run {nsteps}
print "stress_control: done"
"""


def run_case(tau, seed, args, workdir):
    out = os.path.join(workdir, f"tau{tau}_s{seed}.dat")
    deck = os.path.join(workdir, f"in.tau{tau}_s{seed}")
    if args.reuse and os.path.exists(deck + ".log") and \
            "stress_control: done" in open(deck + ".log").read():
        return tau, seed, np.loadtxt(out, comments="#")[:, 1:], None
    with open(deck, "w") as f:
        f.write(DECK.format(repo=REPO, dt=args.dt, set="base", gdot=args.gdot, tau=tau, hold=args.hold,
                            nsteps=2 * args.cycles * args.hold, out=out))
    proc = subprocess.run([launcher_path(), "-in", deck, "-var", "seed", str(seed), "-log",
                           deck + ".log", "-screen", "none"], capture_output=True, text=True)
    text = open(deck + ".log").read() if os.path.exists(deck + ".log") else ""
    errors = [l for l in (proc.stdout + text).splitlines() if l.startswith("ERROR")]
    if proc.returncode != 0 or "stress_control: done" not in text:
        return tau, seed, None, (errors[0] if errors else f"exit {proc.returncode}")
    data = np.loadtxt(out, comments="#")
    return tau, seed, data[:, 1:], None


def step_responses(data, hold):
    """The responses to each step of the target: the rate over the step,
    (gdot - gdot_old) / (gdot_new - gdot_old), gdot_old and gdot_new the
    mean rates of the second halves of the hold before and of this hold;
    the stress over the target; and gdot_new / (gdot_new - gdot_old)."""
    rate, sigma, target = data[:, 0], data[:, 1], data[:, 2]
    rates, stresses, scales, steps = [], [], [], []
    for start in range(hold, len(rate) - hold + 1, hold):
        old_t, new_t = target[start - 1], target[start]
        steps.append((sigma[start:start + hold] - old_t) / (new_t - old_t))
        old = np.mean(rate[start - hold // 2:start])
        seg = rate[start:start + hold]
        new = np.mean(seg[hold // 2:])
        rates.append((seg - old) / (new - old))
        stresses.append(sigma[start:start + hold] / target[start])
        scales.append(abs(new / (new - old)))
    return np.array(rates), np.array(stresses), np.array(scales), np.array(steps)


def analyse(tau, results, args):
    parts = [step_responses(d, args.hold) for d in results]
    rates = np.concatenate([p[0] for p in parts])
    stresses = np.concatenate([p[1] for p in parts])
    scale = float(np.mean(np.concatenate([p[2] for p in parts])))
    mean = rates.mean(axis=0)
    se = rates.std(axis=0, ddof=1) / np.sqrt(len(rates))
    # the rate within 1 % of its new value: |response - 1| < 0.01 gdot_new / step
    band = 0.01 * scale
    outside = np.nonzero(np.abs(mean - 1.0) > band)[0]
    settle = (outside[-1] + 1) if len(outside) else 0
    all_rates = np.concatenate([d[:, 0] for d in results])
    mean_rate = float(np.mean(np.abs(all_rates)))
    changes = np.concatenate([np.diff(d[:, 0]) for d in results])
    held = stresses.mean(axis=1)    # each hold's mean stress over its target
    # the stress within 1 % of the new target: |response - 1| < 0.01 / 0.2 (a 20 % step)
    sresp = np.concatenate([p[3] for p in parts]).mean(axis=0)
    s_out = np.nonzero(np.abs(sresp - 1.0) > 0.05)[0]
    s_settle = (s_out[-1] + 1) if len(s_out) else 0
    return dict(tau=tau, tau_steps=tau / args.dt,
                stress_settle_steps=int(s_settle), stress_settle_over_tau=s_settle * args.dt / tau,
                rate_settle_steps=int(settle), rate_settle_time=settle * args.dt,
                rate_settle_strain=settle * args.dt * mean_rate,
                band_over_step=band, rate_response_se=float(np.mean(se)),
                overshoot=float(max(0.0, mean.max() - 1.0)),
                held_stress_over_target=float(held.mean()),
                held_stress_se=float(held.std(ddof=1) / np.sqrt(len(held))),
                stress_std_over_target=float(np.mean(stresses.std(axis=1))),
                rate_std_over_mean=float(np.std(all_rates) / mean_rate),
                rate_change_ac1=float(np.corrcoef(changes[:-1], changes[1:])[0, 1]),
                mean_rate=mean_rate, steps_averaged=len(rates))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--taus", type=float, nargs="+", default=[0.001, 0.002, 0.005, 0.01, 0.02])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--gdot", type=float, default=0.01)
    parser.add_argument("--dt", type=float, default=0.001)
    parser.add_argument("--cycles", type=int, default=8)
    parser.add_argument("--hold", type=int, default=2000)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--workdir", default="/tmp/stress-settle")
    parser.add_argument("--reuse", action="store_true",
                        help="analyse the runs of WORKDIR that finished instead of running them again")
    parser.add_argument("--out", default=os.path.join(REPO, "bench", "results", "stress_control.csv"))
    args = parser.parse_args(argv)
    os.makedirs(args.workdir, exist_ok=True)
    tasks = [(tau, seed) for tau in args.taus for seed in args.seeds]
    by_tau = {tau: [] for tau in args.taus}
    failures = {}
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        for tau, seed, data, error in pool.map(lambda t: run_case(*t, args, args.workdir), tasks):
            if error:
                failures[tau] = error
            else:
                by_tau[tau].append(data)
    rows = []
    for tau in args.taus:
        if tau in failures or not by_tau[tau]:
            rows.append(dict(tau=tau, tau_steps=tau / args.dt, error=failures.get(tau, "")))
        else:
            rows.append(analyse(tau, by_tau[tau], args))
        print(rows[-1], flush=True)
    names = sorted({k for r in rows for k in r}, key=lambda k: list(rows[-1]).index(k)
                   if k in rows[-1] else 99)
    with open(args.out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=names)
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


if __name__ == "__main__":
    main()
