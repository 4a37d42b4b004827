"""Run realisations of in.reversal with lmp_lubcontact, J at a time, and average them.

A case is a dict: key, settings (of a scale, protocol.SCALES), rate, dir (its
output folder), extra (-var words for the deck) and optionally image_prefix
(the dump-image snapshots of seed 1).  Realisation <seed> of a case writes
dir/r<seed>.dat, its log dir/log.r<seed> and its PDF(h) snapshots
dir/pdf_r<seed>_{steady,rest,reversed}.dat.

The decks are the package's data: data/examples/reversal/ (in.reversal,
in.cost and what they include), data/examples/packing/in.packing and
data/potentials/ness_sun.lubcontact, laid out as in the repository so that
the decks' relative paths hold (in the repository they are links to
examples/ and potentials/; an installed package holds copies).
"""

import concurrent.futures
import csv
import os
import subprocess
import time

from .. import analysis
from .. import launcher_path as launcher
from .protocol import DECK_SWITCHES

DATA_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
DECK_DIR = os.path.join(DATA_DIR, "examples", "reversal")


def deck_dir():
    """The folder of in.reversal and in.cost, or FileNotFoundError saying what is missing
    (the decks' relative paths: ../packing/in.packing, ../../potentials/ness_sun.lubcontact)."""
    for path in (os.path.join(DECK_DIR, "in.reversal"),
                 os.path.join(DECK_DIR, "..", "packing", "in.packing"),
                 os.path.join(DECK_DIR, "..", "..", "potentials", "ness_sun.lubcontact")):
        if not os.path.exists(path):
            raise FileNotFoundError(
                f"{os.path.normpath(path)} not found: lubcontact.reversal needs its decks, "
                f"the package data in {DATA_DIR} (reinstall the package from the repository)")
    return DECK_DIR


def run_deck(deck, log, words):
    """Run a deck of the reversal folder (in.reversal, in.cost) there, logging to
    log; words: more command-line words, e.g. -var NAME VALUE."""
    args = [launcher(), "-in", deck, "-log", log, "-screen", "none", "-nocite"] + list(words)
    subprocess.run(args, cwd=deck_dir(), check=True)


def run_one(settings, rate, seed, outdir, extra=(), image_prefix=None):
    """One realisation; returns (seed, output file, wall seconds).

    image_prefix: also render the dump-image snapshots <prefix>_{steady,rest,reversed}.png."""
    os.makedirs(outdir, exist_ok=True)
    out = os.path.join(outdir, f"r{seed}.dat")
    args = ["-var", "seed", str(seed), "-var", "gdot", str(rate), "-var", "out", out,
            "-var", "pdf_prefix", os.path.join(outdir, f"pdf_r{seed}")]
    for key in ("N", "phi", "dt", "pre_strain", "rest_strain", "post_strain", "npoints",
                "per_decade", "ramp_strain", "ramp_floor", "post_rate"):
        args += ["-var", key, str(settings[key])]
    for key in DECK_SWITCHES:
        args += ["-var", key, "yes" if settings[key] else "no"]
    if image_prefix:
        args += ["-var", "images", "yes", "-var", "image_prefix", image_prefix]
    args += list(extra)
    start = time.time()
    run_deck("in.reversal", os.path.join(outdir, f"log.r{seed}"), args)
    return seed, out, time.time() - start


def finished(case_dir, seed):
    """Whether realisation seed in case_dir ran to its end (its log says so)."""
    log = os.path.join(case_dir, f"log.r{seed}")
    if not os.path.exists(log) or not os.path.exists(os.path.join(case_dir, f"r{seed}.dat")):
        return False
    with open(log) as f:
        return "reversal: done" in f.read()


def run_cases(cases, realisations, jobs, reuse=False, resume=False):
    """Every realisation of every case, J at a time; returns {key: [tables]}.

    reuse: run nothing, read the r<seed>.dat an earlier run left in each dir.
    resume: run only the realisations that have not finished (see finished())."""
    tasks = [(case, seed) for case in cases for seed in range(1, realisations + 1)]
    results = {case["key"]: [] for case in cases}
    if reuse or resume:
        for case, seed in tasks:
            if reuse or finished(case["dir"], seed):
                results[case["key"]].append(
                    analysis.read_table(os.path.join(case["dir"], f"r{seed}.dat")))
        if reuse:
            return results
        tasks = [(case, seed) for case, seed in tasks if not finished(case["dir"], seed)]
        print(f"reversal: resuming, {len(tasks)} realisations left to run", flush=True)
    done = 0
    t0 = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(run_one, case["settings"], case["rate"], seed, case["dir"],
                               case.get("extra", ()),
                               case.get("image_prefix") if seed == 1 else None): case["key"]
                   for case, seed in tasks}
        for future in concurrent.futures.as_completed(futures):
            key = futures[future]
            seed, out, wall = future.result()
            results[key].append(analysis.read_table(out))
            done += 1
            print(f"reversal: {done}/{len(tasks)} done ({key}, seed {seed}, "
                  f"{wall:.0f} s; {time.time() - t0:.0f} s elapsed)", flush=True)
    return results


def average_cases(cases, tables, outdir):
    """Ensemble means of every case, written as outdir/mean_<key>.csv; returns {key: mean}."""
    means = {}
    for case in cases:
        words = list(case.get("extra", ()))
        stress = any(words[k:k + 3] == ["-var", "control", "stress"] for k in range(len(words)))
        means[case["key"]], _ = analysis.average_tables(tables[case["key"]],
                                                        same_strain=not stress)
        write_csv(os.path.join(outdir, f"mean_{case['key']}.csv"), means[case["key"]])
    return means


def write_csv(path, table):
    names = list(table.keys())
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(names)
        for row in zip(*(table[n] for n in names)):
            writer.writerow([f"{v:.6g}" for v in row])
