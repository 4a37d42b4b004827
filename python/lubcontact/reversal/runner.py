"""Run realisations of in.reversal with lmp_lubcontact and average them.

How they run (J at a time on this machine, as LAMMPS partitions, or as a Slurm
job array) is engines.py's; the words of each (realisation_words) are the same
whichever runs it.

A case is a dict: key, settings (of a scale, protocol.SCALES), rate, dir (its
output folder), extra (-var words for the deck) and optionally image_prefix
(the dump-image snapshots of seed 1).  Realisation <seed> of a case writes
dir/r<seed>.dat, its log dir/log.r<seed> and its PDF(h) snapshots
dir/pdf_r<seed>_{steady,rest,reversed}.dat, and the deck words it runs with
dir/words.r<seed>.json (identity()): a realisation whose words are those of one
that finished in another folder of the same output tree is copied from there,
not run again (share_from of run_cases).

The decks are the package's data: data/examples/reversal/ (in.reversal,
in.cost and what they include), data/examples/packing/in.packing and
data/potentials/ness_sun.lubcontact, laid out as in the repository so that
the decks' relative paths hold (in the repository they are links to
examples/ and potentials/; an installed package holds copies).
"""

import csv
import glob
import json
import os
import shutil
import subprocess
import time

from .. import analysis
from .. import launcher_path as launcher
from .protocol import DECK_SWITCHES, PROTOCOL_OFF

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


def deck_command(deck, log, words):
    """lmp_lubcontact running a deck of the reversal folder (in.reversal, in.cost), logging
    to log; words: more command-line words, e.g. -var NAME VALUE."""
    return [launcher(), "-in", deck, "-log", log, "-screen", "none", "-nocite"] + list(words)


def run_deck(deck, log, words):
    """Run deck_command(deck, log, words) in the reversal folder."""
    subprocess.run(deck_command(deck, log, words), cwd=deck_dir(), check=True)


def deck_words(settings, rate, seed, extra=()):
    """The -var words of one realisation of in.reversal, less its output paths."""
    args = ["-var", "seed", str(seed), "-var", "gdot", str(rate)]
    for key in ("N", "phi", "dt", "pre_strain", "rest_strain", "post_strain", "npoints",
                "per_decade", "ramp_strain", "ramp_floor", "post_rate"):
        args += ["-var", key, str(settings[key])]
    for key in DECK_SWITCHES:
        args += ["-var", key, "yes" if settings[key] else "no"]
    # the cheaper pre-shear and rest, only where they differ from the deck's defaults
    # (so that the words, and the identity of earlier runs, stay as they were)
    for key, default in PROTOCOL_OFF.items():
        value = settings.get(key, default)
        if value != default:
            args += ["-var", key, ("yes" if value else "no") if isinstance(default, bool)
                     else str(value)]
    return args + list(extra)


# deck variables that say where the output goes, add pictures or keep checkpoints,
# not what is simulated
# (branch_from: the checkpoint a run starts from, which gives the table of one run
# from strain 0 with checkpoints at the same steps)
OUTPUT_VARS = ("out", "pdf_prefix", "images", "image_prefix", "checkpoint", "checkpoint_every",
               "resume", "checkpoint_quit", "branch_from")


def identity(words):
    """What in.reversal runs with words: {variable: value} as LAMMPS takes them (the
    first -var of a name wins), without OUTPUT_VARS, and any other word in order."""
    variables, others, k = {}, [], 0
    while k < len(words):
        if words[k] == "-var" and k + 2 < len(words):
            variables.setdefault(words[k + 1], words[k + 2])
            k += 3
        else:
            others.append(words[k])
            k += 1
    return dict(variables={k: v for k, v in sorted(variables.items()) if k not in OUTPUT_VARS},
                others=others)


def output_words(outdir, seed, image_prefix=None):
    """The -var words of where realisation seed writes in outdir (and its pictures)."""
    words = ["-var", "out", os.path.join(outdir, f"r{seed}.dat"),
             "-var", "pdf_prefix", os.path.join(outdir, f"pdf_r{seed}")]
    if image_prefix:
        words += ["-var", "images", "yes", "-var", "image_prefix", image_prefix]
    return words


def realisation_words(settings, rate, seed, outdir, extra=(), image_prefix=None):
    """Every -var word of one realisation, the same for every engine (engines.py)."""
    return output_words(outdir, seed, image_prefix) + deck_words(settings, rate, seed, extra)


def run_one(settings, rate, seed, outdir, extra=(), image_prefix=None, launch=()):
    """One realisation; returns (seed, output file, wall seconds).

    image_prefix: also render the dump-image snapshots <prefix>_{steady,rest,reversed}.png;
    launch: words before lmp_lubcontact, e.g. mpirun -np 2 (default: one process)."""
    os.makedirs(outdir, exist_ok=True)
    start = time.time()
    words = realisation_words(settings, rate, seed, outdir, extra, image_prefix)
    log = os.path.join(outdir, f"log.r{seed}")
    code = subprocess.run(list(launch) + deck_command("in.reversal", log, words),
                          cwd=deck_dir()).returncode
    if code or not finished(outdir, seed, stop_after(extra)):
        raise Failed(f"{log} (exit code {code}): {deck_message(log)}")
    return seed, os.path.join(outdir, f"r{seed}.dat"), time.time() - start


class Failed(SystemExit):
    """A realisation that failed or stopped before its end (run_one)."""


def deck_message(log):
    """The last line of log that in.reversal printed or LAMMPS's ERROR line, if any."""
    said = "(no log)"
    if os.path.exists(log):
        said = "(no message from in.reversal in its log)"
        with open(log, errors="replace") as f:
            for line in f:
                if line.startswith(("in.reversal:", "ERROR")):
                    said = line.strip()
    return said


END_LINE = "reversal: done"
# what in.reversal prints when stop_after pre_shear ends it after phase 1's checkpoint
STOP_LINE = "in.reversal: stop_after pre_shear: stopping after checkpoint"


def stop_after(words):
    """The -var stop_after of deck words (None when they give none)."""
    return identity(list(words))["variables"].get("stop_after")


def checkpoint_label(case_dir, seed):
    """ck_label of the checkpoint case_dir/ckpt.r<seed>.state (None if there is none)."""
    path = os.path.join(case_dir, f"ckpt.r{seed}.state")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        for line in f:
            words = line.split()
            if words[:3] == ["variable", "ck_label", "string"] and len(words) > 3:
                return words[3].strip("'\"")
    return None


def finished(case_dir, seed, stop=None):
    """Whether realisation seed in case_dir ran to its end (its log says so); with stop
    pre_shear (a run of stop_after pre_shear), whether its log has the stop line and its
    checkpoint is the one at the end of phase 1."""
    log = os.path.join(case_dir, f"log.r{seed}")
    if not os.path.exists(log) or not os.path.exists(os.path.join(case_dir, f"r{seed}.dat")):
        return False
    with open(log) as f:
        text = f.read()
    if stop in (None, "none"):
        return END_LINE in text
    return STOP_LINE in text and checkpoint_label(case_dir, seed) == "phase1_end"


def case_finished(case, seed):
    """finished() of realisation seed of a case, by its own -var stop_after."""
    return finished(case["dir"], seed, stop_after(case.get("extra", ())))


class Unfinished(SystemExit):
    """Realisations that reuse (--no-run) would read although they did not finish; a
    SystemExit, so that uncaught it ends the command with its message."""


def check_finished(tasks):
    """Raise Unfinished naming every (case, seed) of tasks whose table is missing or whose
    log lacks the deck's end line (tables without a log, copied from elsewhere, pass)."""
    bad = []
    for case, seed in tasks:
        table, log = (os.path.join(case["dir"], name) for name in (f"r{seed}.dat", f"log.r{seed}"))
        if not os.path.exists(table):
            bad.append(table + " (missing)")
        elif os.path.exists(log) and not case_finished(case, seed):
            bad.append(log + " (no 'reversal: done')")
    if bad:
        raise Unfinished("reversal: --no-run: these realisations did not finish: "
                         + ", ".join(bad) + "; run them with --resume")


def trunk_of(tasks, k):
    """The index in tasks of the run task k branches from (the same seed in the folder of
    its case's branch_from), or None (no branch_from, or that run is not among tasks)."""
    case, seed = tasks[k]
    trunk = case.get("branch_from")
    for j, (other, other_seed) in enumerate(tasks):
        if trunk and other_seed == seed and os.path.abspath(other["dir"]) == \
                os.path.abspath(trunk):
            return j
    return None


def words_file(case_dir, seed):
    return os.path.join(case_dir, f"words.r{seed}.json")


def case_identity(case, seed):
    return identity(deck_words(case["settings"], case["rate"], seed, case.get("extra", ())))


def identical(root, since, want, seed, own_dir):
    """A folder under root, not own_dir, holding realisation seed finished with the
    identity want, its log written at `since` or later; None if there is none."""
    for path in sorted(glob.glob(os.path.join(root, "**", f"words.r{seed}.json"), recursive=True)):
        folder = os.path.dirname(path)
        if os.path.abspath(folder) == os.path.abspath(own_dir) or not finished(folder, seed):
            continue
        if os.path.getmtime(os.path.join(folder, f"log.r{seed}")) < since:
            continue
        with open(path) as f:
            if json.load(f) == want:
                return folder
    return None


def copy_realisation(source, case_dir, seed):
    """Copy realisation seed's table, log, PDF(h) snapshots and words to case_dir."""
    os.makedirs(case_dir, exist_ok=True)
    names = [f"r{seed}.dat", f"log.r{seed}", f"words.r{seed}.json"]
    names += [os.path.basename(p) for p in glob.glob(os.path.join(source, f"pdf_r{seed}_*.dat"))]
    for name in names:
        shutil.copy2(os.path.join(source, name), os.path.join(case_dir, name))


def run_cases(cases, realisations, jobs, reuse=False, resume=False, share_from=None,
              engine=None):
    """Every realisation of every case, J at a time; returns {key: [tables]}.

    reuse: run nothing, read the r<seed>.dat an earlier run left in each dir (and
    refuse, check_finished(), when one did not finish).
    resume: run only the realisations that have not finished (see finished()).
    share_from: (root, since): a realisation that finished in another folder under
    root with the same identity() and a log written at since or later is copied
    from there instead of run (not those that render snapshots).
    engine: how they run (engines.Engine; default: the local pool, one process each);
    one that only writes a job script or prints the commands returns no tables of them."""
    from . import engines       # which imports this module
    tasks = [(case, seed) for case in cases for seed in range(1, realisations + 1)]
    results = {case["key"]: [] for case in cases}
    if reuse:
        check_finished(tasks)
    if reuse or resume:
        for case, seed in tasks:
            if reuse or case_finished(case, seed):
                results[case["key"]].append(
                    analysis.read_table(os.path.join(case["dir"], f"r{seed}.dat")))
        if reuse:
            return results
        tasks = [(case, seed) for case, seed in tasks if not case_finished(case, seed)]
        print(f"reversal: resuming, {len(tasks)} realisations left to run", flush=True)
    if share_from:
        left = []
        for case, seed in tasks:
            source = (None if case.get("image_prefix") and seed == 1 else
                      identical(*share_from, case_identity(case, seed), seed, case["dir"]))
            if source is None:
                left.append((case, seed))
                continue
            copy_realisation(source, case["dir"], seed)
            results[case["key"]].append(
                analysis.read_table(os.path.join(case["dir"], f"r{seed}.dat")))
            print(f"reversal: {case['key']}, seed {seed}: the same run as {source}, copied",
                  flush=True)
        tasks = left
        for case, seed in tasks:    # what each runs with, for later runs to find
            os.makedirs(case["dir"], exist_ok=True)
            if engines.resumes(case, seed, resume) and os.path.exists(
                    words_file(case["dir"], seed)):
                continue    # the words it started with; the deck checks that they are these
            with open(words_file(case["dir"], seed), "w") as f:
                json.dump(case_identity(case, seed), f, indent=1)
    done = 0
    t0 = time.time()
    for key, seed, out, wall in engines.launch(tasks, engine or engines.Engine(jobs=jobs),
                                               resume):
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
