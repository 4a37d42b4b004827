"""Cost of fix lubcontact/shear_stress against the pair style it reads.

    /usr/bin/python3 bench/stress_cost.py [--N 400 1000] [--phi 0.54] [--repeats 3] [--steps 3000]
        [--note TEXT]

For each packing (a sheared state as bench/lcbench.py develops it) the same
steady-shear steps run on one rank in three variants: rate (fix deform erate
0.01), rate+virial (the same, with the global virial tallied every step, as
the fix makes LAMMPS do: fix ave/time 1 1 1 of a compute pressure) and stress
(fix lubcontact/shear_stress at the steady stress, tau 0.01, driving fix
deform).  Interleaved pieces: each repeat runs the pairs (rate, stress),
(rate+virial, rate), (stress, rate+virial), two at a time, one per core, so
that the host's spells slow both of a pair alike.  From LAMMPS's timing
breakdown, per step: Pair (the virial tally makes pair lubcontact leave its
batched loop for the one that tallies), Modify (the fix's own work, its
Modify time minus that of rate+virial) and the whole step.  Medians and
ranges over the pieces go to bench/results/stress_cost.csv, headed by --note
(say how loaded the machine was: check uptime before and after).  On a shared
machine the numbers are indicative only.
"""

import argparse
import concurrent.futures
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcbench  # noqa: E402

VARIANTS = ("rate", "rate+virial", "stress")
PAIRS = (("rate", "stress"), ("rate+virial", "rate"), ("stress", "rate+virial"))


def deck(variant, data, steps, dt=0.001, warmup=200):
    lines = ["units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
             "newton on", f"read_data {data}"] + lcbench.model_lines("lubcontact") + [
        "neighbor 0.1 bin", "neigh_modify every 1 delay 0 check yes", f"timestep {dt}",
        "fix move all nve/sphere", "compute stress all lubcontact/stress"]
    if variant == "stress":
        lines += ["fix shear all deform 1 xy erate 0.01 remap v flip yes",
                  "variable sxy equal c_stress[1][4]", "fix avg all ave/time 1 1 1 v_sxy ave running",
                  f"run {warmup}", "variable s0 equal $(f_avg)", "unfix avg", "unfix shear",
                  "fix ss all lubcontact/shear_stress ${s0} tau 0.01 rate0 0.01",
                  "variable tilt equal f_ss[3]", "variable hrate equal f_ss[4]",
                  "fix shear all deform 1 xy variable v_tilt v_hrate remap v flip yes"]
    else:
        lines += ["fix shear all deform 1 xy erate 0.01 remap v flip yes", f"run {warmup}"]
        if variant == "rate+virial":
            lines += ["compute p all pressure NULL virial", "fix pv all ave/time 1 1 1 c_p[4]"]
    lines += [f"run {steps}"]
    return "\n".join(lines) + "\n"


def timed(variant, data, steps):
    out = lcbench.run_deck(deck(variant, data, steps))
    return dict(loop=lcbench.loop_times(out)[-1] / steps, pair=lcbench.pair_times(out)[-1] / steps,
                modify=lcbench.section_times(out, "Modify")[-1] / steps)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--N", type=int, nargs="+", default=[400, 1000])
    parser.add_argument("--phi", type=float, nargs="+", default=[0.54])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--note", default="measured on a shared 2-core machine under other users' "
                        "load: indicative only", help="the csv's note on the machine's load")
    args = parser.parse_args(argv)
    rows = []
    for N, phi, data in lcbench.developed_states(args.N, args.phi):
        t = {v: [] for v in VARIANTS}
        for _ in range(args.repeats):
            for pair in PAIRS:
                with concurrent.futures.ThreadPoolExecutor(2) as pool:
                    futures = {v: pool.submit(timed, v, data, args.steps) for v in pair}
                    for v, f in futures.items():
                        t[v].append(f.result())
        row = dict(N=N, phi=phi, pieces=len(t["rate"]))
        for v in VARIANTS:
            for key in ("loop", "pair", "modify"):
                row[f"{v}_{key}_us"] = 1e6 * lcbench.median([x[key] for x in t[v]])
        ratios = lambda a, b, key: [x[key] / y[key] for x, y in zip(t[a], t[b])]
        row.update(zip(("pair_virial_over_pair", "min", "max"),
                       lcbench.median_range(ratios("rate+virial", "rate", "pair"))))
        fix_us = [1e6 * (x["modify"] - y["modify"]) for x, y in zip(t["stress"], t["rate+virial"])]
        row.update(zip(("fix_us_per_step", "fix_us_min", "fix_us_max"), lcbench.median_range(fix_us)))
        row["fix_over_pair"] = row["fix_us_per_step"] / row["stress_pair_us"]
        row.update(zip(("step_stress_over_rate", "step_ratio_min", "step_ratio_max"),
                       lcbench.median_range(ratios("stress", "rate", "loop"))))
        rows.append(row)
        lcbench.print_row(row)
    lcbench.write_results("stress_cost", rows, argv, args.note)


if __name__ == "__main__":
    main()
