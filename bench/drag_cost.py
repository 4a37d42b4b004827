"""Cost of fix lubcontact/drag against the pair style it accompanies.

    /usr/bin/python3 bench/drag_cost.py [--N 1000 5000] [--phi 0.54] [--repeats 5] [--steps 2000]

For each packing (N, phi; a sheared state as bench/pair_cost.py develops it)
it runs the same steady-shear steps on one rank with the full pair model
(lubcontact) and with the full model plus the drag (lubcontact+drag), the two
at the same time, one per core, so that the host's spells slow both alike;
repeated. From LAMMPS's timing breakdown: the drag's time is the difference of
the two runs' Modify times (fix nve/sphere and fix deform run in both), its
share = that / the Pair time of the run with the drag, the Modify time of the
run without it (the other fixes), and the ratio of the two runs' whole step
times. Medians and ranges over the repeats go to
bench/results/drag_cost.csv. Run it on a quiet machine (bench/run drag).
"""

import argparse
import concurrent.futures
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcbench  # noqa: E402

MODELS = ("lubcontact", "lubcontact+drag")


def timed_run(model, data, steps):
    out = lcbench.run_deck(lcbench.timing_deck(model, data, steps))
    return dict(loop=lcbench.loop_times(out)[-1], pair=lcbench.pair_times(out)[-1],
                modify=lcbench.section_times(out, "Modify")[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--N", type=int, nargs="+", default=[1000, 5000])
    parser.add_argument("--phi", type=float, nargs="+", default=[0.54])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--steps", type=int, default=2000)
    args = parser.parse_args(argv)
    rows = []
    for N, phi, data in lcbench.developed_states(args.N, args.phi):
        shares, step_ratios, drag_us, others_us = [], [], [], []
        for _ in range(args.repeats):
            with concurrent.futures.ThreadPoolExecutor(2) as pool:
                futures = {m: pool.submit(timed_run, m, data, args.steps) for m in MODELS}
                t = {m: f.result() for m, f in futures.items()}
            drag = t["lubcontact+drag"]["modify"] - t["lubcontact"]["modify"]
            shares.append(drag / t["lubcontact+drag"]["pair"])
            step_ratios.append(t["lubcontact+drag"]["loop"] / t["lubcontact"]["loop"])
            drag_us.append(1e6 * drag / args.steps)
            others_us.append(1e6 * t["lubcontact"]["modify"] / args.steps)
        row = dict(N=N, phi=phi, drag_us_per_step=lcbench.median(drag_us),
                   other_fixes_us_per_step=lcbench.median(others_us))
        row.update(zip(("drag_over_pair", "drag_over_pair_min", "drag_over_pair_max"),
                       lcbench.median_range(shares)))
        row.update(zip(("step_with_over_without", "step_ratio_min", "step_ratio_max"),
                       lcbench.median_range(step_ratios)))
        rows.append(row)
        lcbench.print_row(row)
    lcbench.write_results("drag_cost", rows, argv, f"medians (and ranges) of {args.repeats} "
                          f"repeats of {args.steps} steps, the two variants run together")
    return rows


if __name__ == "__main__":
    main()
