"""Cost per particle-step of pair lubcontact against N, memory per particle,
and 1 against 2 ranks (parallel efficiency).

    /usr/bin/python3 bench/scaling.py [--N 500 1000 2000 4000 8000] [--ranks 1 2]
                                      [--repeats 3] [--steps 1000]

Each N gets a developed sheared state (phi 0.54, as in pair_cost.py); the
full model is then timed over the same steps on each rank count, interleaved.
Parallel efficiency = t(1 rank) / (2 t(2 ranks)). Memory: LAMMPS's own
per-rank report times the ranks, and on one rank the process's peak resident
memory (GNU time); per particle as the slope between successive N, since both
have fixed parts.
Writes bench/results/scaling.csv and scaling.png.
"""

import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcbench  # noqa: E402


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(8, 3.2))
    for ranks in sorted({r["ranks"] for r in rows}):
        sel = [r for r in rows if r["ranks"] == ranks]
        ax1.plot([r["N"] for r in sel], [r["ns_per_particle_step"] for r in sel], "o-",
                 label=f"{ranks} rank{'s' if ranks > 1 else ''}")
    ax1.set_xscale("log")
    ax1.set_ylim(bottom=0)
    ax1.set_xlabel("N")
    ax1.set_ylabel("wall ns per particle-step\n(times ranks: CPU cost)")
    ax1.legend()
    one = [r for r in rows if r["ranks"] == 1]
    ax2.plot([r["N"] for r in one], [r["kbytes_per_particle"] for r in one], "s-",
             label="LAMMPS report / N")
    ax2.plot([r["N"] for r in one], [r["marginal_kbytes_per_particle"] for r in one], "^--",
             label="one more particle (report)")
    ax2.plot([r["N"] for r in one], [r["marginal_rss_kbytes_per_particle"] for r in one], "v-.",
             label="one more particle (peak RSS)")
    ax2.legend()
    ax2.set_xscale("log")
    ax2.set_ylim(bottom=0)
    ax2.set_xlabel("N")
    ax2.set_ylabel("memory, kB per particle")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {os.path.relpath(path, lcbench.REPO)}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--N", type=int, nargs="+", default=[500, 1000, 2000, 4000, 8000])
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--phi", type=float, default=0.54)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, default=1000)
    args = parser.parse_args(argv)
    rows = []
    for N in args.N:
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "state.data")
            lcbench.develop_state(N, args.phi, data)
            times = {r: [] for r in args.ranks}
            memory, rss = {}, {}
            for _ in range(args.repeats):
                for ranks in args.ranks:
                    t, mem, peak = lcbench.time_per_step("lubcontact", data, args.steps, ranks)
                    times[ranks].append(t)
                    memory[ranks] = mem
                    rss[ranks] = peak
        for ranks in args.ranks:
            t = lcbench.median(times[ranks])
            row = dict(N=N, ranks=ranks, us_per_step=1e6 * t,
                       ns_per_particle_step=1e9 * t * ranks / N,
                       parallel_efficiency=lcbench.median(times[args.ranks[0]]) * args.ranks[0]
                       / (t * ranks),
                       kbytes_per_particle=1024.0 * memory[ranks] * ranks / N)
            row["mbytes_total"] = memory[ranks] * ranks
            row["peak_rss_mbytes"] = rss[ranks] / 1024.0    # one rank only
            rows.append(row)
            lcbench.print_row(row)
    # memory of one more particle: the slope between successive N (both measures have
    # fixed parts: LAMMPS allocates in pages, the process holds the libraries)
    for ranks in args.ranks:
        sel = sorted((r for r in rows if r["ranks"] == ranks), key=lambda r: r["N"])
        for prev, row in zip([None] + sel[:-1], sel):
            dn = (row["N"] - prev["N"]) if prev else 0
            row["marginal_kbytes_per_particle"] = \
                1024.0 * (row["mbytes_total"] - prev["mbytes_total"]) / dn if dn else float("nan")
            row["marginal_rss_kbytes_per_particle"] = \
                1024.0 * (row["peak_rss_mbytes"] - prev["peak_rss_mbytes"]) / dn if dn else float("nan")
    lcbench.write_results("scaling", rows, argv, f"medians of {args.repeats} interleaved "
                          f"repeats of {args.steps} steps; ns_per_particle_step counts CPU time "
                          f"(wall x ranks)")
    plot(rows, os.path.join(lcbench.RESULTS, "scaling.png"))
    return rows


if __name__ == "__main__":
    main()
