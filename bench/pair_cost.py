"""Per-step cost of pair lubcontact against stock LAMMPS pair styles, side by side.

    /usr/bin/python3 bench/pair_cost.py [--N 1000 5000] [--phi 0.54 0.47] [--ranks 1 2]
                                        [--repeats 3] [--steps 2000]

For each packing (N, phi) it develops a sheared state with pair lubcontact
(strain 0.5, so contacts exist), then times the same steady-shear steps
(rate 0.01) from that state with
  lubcontact          the full model (lubrication full, contact with history)
  lubcontact-squeeze  squeeze lubrication only, contact with history
  lubcontact-contact  no lubrication: contact with history only, the same physics as gran
  gran                pair gran/hooke/history (contact only: the floor of a history loop)
  lubpoly+gran        hybrid/overlay lubricate/poly + gran/hooke/history (newton off)
on 1 and 2 ranks, interleaved and repeated; writes the median time per step,
the ratios of the medians and the range of lubcontact / gran over the repeats
to bench/results/pair_cost.csv. Run it on a quiet machine
(bench/run takes a lock and waits for one).

On one rank, each repeat also runs lubcontact and gran at the same time, one on
each of two cores (gran for as many more steps as it is faster, so that the two
last about as long): the host's slow and fast spells then hit both alike, and
the ratio of that pair of runs (together_lubcontact_over_gran, the median and
range over the repeats) varies far less from repeat to repeat than the ratio
of runs made one after the other.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcbench  # noqa: E402

MODELS = ("lubcontact", "lubcontact-squeeze", "lubcontact-contact", "gran", "lubpoly+gran")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--N", type=int, nargs="+", default=[1000, 5000])
    parser.add_argument("--phi", type=float, nargs="+", default=[0.54, 0.47])
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, default=2000)
    args = parser.parse_args(argv)
    rows = []
    for N, phi, data in lcbench.developed_states(args.N, args.phi):
        for ranks in args.ranks:
            times = {m: [] for m in MODELS}
            memory = {}
            together = []
            for _ in range(args.repeats):
                for model in MODELS:    # interleaved
                    t, mem, _ = lcbench.time_per_step(model, data, args.steps, ranks)
                    times[model].append(t)
                    memory[model] = mem
                if ranks == 1 and (os.cpu_count() or 1) >= 2:
                    gran_speedup = max(1, round(times["lubcontact"][-1] / times["gran"][-1]))
                    t = lcbench.times_per_step_together(
                        {"lubcontact": args.steps, "gran": gran_speedup * args.steps}, data)
                    together.append(t["lubcontact"] / t["gran"])
            med = {m: lcbench.median(t) for m, t in times.items()}
            row = dict(N=N, phi=phi, ranks=ranks)
            row.update({f"{m}_us_per_step": 1e6 * med[m] for m in MODELS})
            row["lubcontact_over_gran"] = med["lubcontact"] / med["gran"]
            # the two runs of one repeat are neighbours in time: their ratio
            # shows how far the host's drifts move it
            per_repeat = [l / g for l, g in zip(times["lubcontact"], times["gran"])]
            row["lubcontact_over_gran_min"] = min(per_repeat)
            row["lubcontact_over_gran_max"] = max(per_repeat)
            stats = lcbench.median_range(together) if together else (float("nan"),) * 3
            row.update(zip(("together_lubcontact_over_gran", "together_min",
                            "together_max"), stats))
            row["lubpoly_gran_over_lubcontact"] = med["lubpoly+gran"] / med["lubcontact"]
            row["squeeze_over_full"] = med["lubcontact-squeeze"] / med["lubcontact"]
            row["contact_only_over_gran"] = med["lubcontact-contact"] / med["gran"]
            row["lubcontact_mbytes_per_rank"] = memory["lubcontact"]
            row["spread_lubcontact"] = (max(times["lubcontact"]) - min(times["lubcontact"])) \
                / med["lubcontact"]
            rows.append(row)
            lcbench.print_row(row)
    lcbench.write_results("pair_cost", rows, argv, f"medians of {args.repeats} interleaved "
                          f"repeats of {args.steps} steps; spread = (max-min)/median")
    return rows


if __name__ == "__main__":
    main()
