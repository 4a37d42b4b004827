"""Two or more builds of the package side by side on the cost benchmark's deck.

    /usr/bin/python3 bench/compare_builds.py BUILD_DIR [BUILD_DIR ...] [--N 1000]
                                             [--phi 0.54] [--repeats 5] [--steps 2000]
                                             [--kernels auto generic simd] [--together]
                                             [--model lubcontact|lubcontact-contact|...]
                                             [--cpu N]

Each BUILD_DIR is a CMake build folder holding lmp_lubcontact (configure a
second one from another checkout or with other flags). Their runs of the same
developed state (steady shear, full model) interleave with runs of
gran/hooke/history, and the medians of loop and pair time are printed with
each build's ratio to gran/hooke/history (--model: another of bench/lcbench.py's
models, e.g. lubcontact-contact for lubrication none). With --kernels generic simd each
build runs once per value of pair_style lubcontact's kernel keyword (every
build must know that keyword). For the effect of a change to the pair loop;
run it on a quiet machine (bench/run is not needed: nothing is written).

With --together and two builds, each repeat runs the two builds' decks at the
same time, one on each core, so that the host's slow and fast spells hit both
alike; it also prints the median and range over the repeats of the second
build's pair time over the first's, steadier than the ratio of the medians
of runs made one after the other. That holds only while the two cores are
alike: on a host whose cores differ in speed (this one's did, by half, in
the spells of one session) the ratio follows which build landed on which
core, and --cpu N (every run on CPU N, one after the other) is the way.
"""

import argparse
import concurrent.futures
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcbench  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("builds", nargs="+")
    parser.add_argument("--N", type=int, default=1000)
    parser.add_argument("--phi", type=float, default=0.54)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--kernels", nargs="+", default=[None],
                        help="values of pair_style lubcontact's kernel keyword to run each build with")
    parser.add_argument("--model", default="lubcontact",
                        help="the pair model timed (a model of bench/lcbench.py)")
    parser.add_argument("--cpu", type=int, default=None,
                        help="run everything on this CPU only, one run after the other")
    parser.add_argument("--together", action="store_true",
                        help="run the two builds at the same time, one per core")
    args = parser.parse_args(argv)
    if args.together and (len(args.builds) != 2 or len(args.kernels) != 1):
        parser.error("--together compares two builds, with one kernel value")
    if args.cpu is not None:
        if args.together:
            parser.error("--cpu runs one after the other: not with --together")
        os.sched_setaffinity(0, {args.cpu})    # the runs inherit it
    launchers = [os.path.join(os.path.abspath(b), "lmp_lubcontact") for b in args.builds]
    for exe in launchers:
        if not os.access(exe, os.X_OK):
            parser.error(f"no lmp_lubcontact in {os.path.dirname(exe)}")
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "state.data")
        lcbench.develop_state(args.N, args.phi, data)
        lubcontact = lcbench.timing_deck(args.model, data, args.steps)
        decks = {kernel: lubcontact.replace("pair_style lubcontact",
                                            f"pair_style lubcontact kernel {kernel}")
                 for kernel in args.kernels if kernel}
        decks[None] = lubcontact
        decks["gran"] = lcbench.timing_deck("gran", data, args.steps)
        runs = [(exe, kernel) for exe in launchers for kernel in args.kernels]
        runs.append((launchers[0], "gran"))
        times = {run: [] for run in runs}

        def timed(exe, deck):
            out = lcbench.run_deck(decks[deck], cwd=tmp, executable=exe)
            times[(exe, deck)].append((lcbench.loop_times(out)[-1], lcbench.pair_times(out)[-1]))

        for _ in range(args.repeats):
            if args.together:
                with concurrent.futures.ThreadPoolExecutor(2) as pool:
                    for future in [pool.submit(timed, *run) for run in runs[:2]]:
                        future.result()
                timed(*runs[-1])    # gran/hooke/history alone
            else:
                for run in runs:
                    timed(*run)
    gran_loop = statistics.median(t for t, _ in times[(launchers[0], "gran")])
    for (exe, deck), values in times.items():
        loop = statistics.median(t for t, _ in values)
        pair = statistics.median(p for _, p in values)
        if deck == "gran":
            label, ratio = "gran/hooke/history", ""
        else:
            label = os.path.dirname(exe) + (f" kernel {deck}" if deck else "")
            ratio = f"  loop / gran {loop / gran_loop:.3f}"
        print(f"{label:50s} loop {loop:.4f} s  pair {pair:.4f} s{ratio}")
    if args.together:
        first, second = (times[run] for run in runs[:2])
        ratios = [b[1] / a[1] for a, b in zip(first, second)]
        print(f"pair time, second build / first, run together: median "
              f"{statistics.median(ratios):.3f} (min {min(ratios):.3f}, max {max(ratios):.3f})")


if __name__ == "__main__":
    main()
