"""Kill in.reversal with SIGKILL at several moments, resume it from its last
checkpoint (-var resume yes) and compare each resumed table with the
uninterrupted run's (checkpoints on, the same words): the largest absolute
difference per column and the rows lost or written twice.

    LUBCONTACT_BUILD_DIR=build /usr/bin/python3 bench/kill_resume.py [--protocol cheaper]

writes bench/results/kill_resume.csv (one row per kill) and
kill_resume_columns.csv (the largest difference of every column per kill),
and prints a Markdown table.  The runs go one at a time, in a scratch folder
(--work); a kill is triggered by the table's rows (written at each output
point), then --delay seconds later, so that it falls inside the next output
interval; 'after checkpoint' kills as soon as a new PREFIX.state appears.
"""

import argparse
import csv
import os
import re
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))

import numpy as np  # noqa: E402

from lubcontact import analysis, launcher_path  # noqa: E402

DECK = os.path.join(HERE, "..", "examples", "reversal")
WORDS = ["-var", "N", "400", "-var", "gdot", "0.003", "-var", "pre_strain", "0.6",
         "-var", "rest_strain", "0.2", "-var", "post_strain", "0.5",
         "-var", "checkpoint_every", "20000", "-var", "seed", "1"]
# more deck words of every run (--protocol), before WORDS: the first -var wins
PROTOCOL = []
# the paper scale's cheaper protocol: a fast pre-shear and a rest until still
CHEAPER = ["-var", "fast_pre_strain", "0.4", "-var", "fast_pre_rate", "5",
           "-var", "rest_until_still", "yes"]
# (moment, phase, rows of that phase written when the kill is armed: then
# --delay seconds, or for 'right after a checkpoint' the next new state file)
MOMENTS = [("pre-shear", 1, 25), ("rest", 2, 15), ("just after reversal", 3, 8),
           ("log window, strain ~0.03", 3, 20), ("log window, after its checkpoint", 3, 24),
           ("near the end", 3, 60), ("right after a checkpoint", 3, 40)]


def rows_by_phase(path):
    """{phase: rows written} of a table being written (its complete lines)."""
    counts = {}
    try:
        with open(path) as f:
            text = f.read()
    except FileNotFoundError:
        return counts
    for line in text.split("\n")[:-1]:         # the last piece may be incomplete
        words = line.split()
        if words and not words[0].startswith("#"):
            counts[words[0]] = counts.get(words[0], 0) + 1
    return counts


def state_generation(prefix):
    try:
        with open(prefix + ".state") as f:
            found = re.search(r"^variable ck_gen equal (\d+)", f.read(), re.M)
        return int(found.group(1)) if found else 0
    except FileNotFoundError:
        return 0


def command(work, name, extra=()):
    out, prefix = os.path.join(work, f"{name}.dat"), os.path.join(work, f"ck_{name}")
    args = [launcher_path(), "-in", "in.reversal", "-screen", "none", "-nocite"] + \
        list(extra) + PROTOCOL + WORDS + ["-var", "out", out, "-var", "pdf_prefix",
                               os.path.join(work, f"pdf_{name}"), "-var", "checkpoint", prefix]
    return args, out, prefix


def run(work, name, extra=(), log=None):
    args, out, prefix = command(work, name, extra)
    log = log or os.path.join(work, f"log.{name}")
    start = time.time()
    subprocess.run(args + ["-log", log], cwd=DECK, check=True)
    return out, log, time.time() - start


def killed_run(work, name, phase, rows, after_checkpoint, delay):
    """Start a run, SIGKILL it at the moment asked; returns (seconds, rows by phase
    and checkpoint generation at the kill)."""
    args, out, prefix = command(work, name)
    for path in (out, prefix + ".state"):
        if os.path.exists(path):
            os.remove(path)
    proc = subprocess.Popen(args + ["-log", os.path.join(work, f"log.{name}.killed")], cwd=DECK)
    start, armed_gen = time.time(), None
    while proc.poll() is None:
        counts = rows_by_phase(out)
        if counts.get(str(phase), 0) >= rows:
            if not after_checkpoint:
                time.sleep(delay)
                break
            if armed_gen is None:
                armed_gen = state_generation(prefix)
            elif state_generation(prefix) > armed_gen:
                break
        time.sleep(0.01)
    if proc.poll() is not None:
        raise RuntimeError(f"{name}: the run ended before the kill")
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    return time.time() - start, rows_by_phase(out), state_generation(prefix)


def compare(reference, resumed):
    """(rows of each, lost, written twice, {column: largest |difference|}) of two tables."""
    a, b = analysis.read_table(reference), analysis.read_table(resumed)
    keys_a = list(zip(a["phase"], a["strain"]))
    keys_b = list(zip(b["phase"], b["strain"]))
    lost = len(set(keys_a) - set(keys_b))
    twice = len(keys_b) - len(set(keys_b))
    diffs = {}
    if len(keys_a) == len(keys_b):
        for column in a:
            d = np.abs(a[column] - b[column])
            both_nan = np.isnan(a[column]) & np.isnan(b[column])
            diffs[column] = float(np.max(np.where(both_nan, 0.0, d)))
    return len(keys_a), len(keys_b), lost, twice, diffs


def copy_decks(work):
    """The decks the runs use, copied into work (examples/reversal, examples/packing,
    potentials, as laid out in the repository), so that editing the repository's
    copies while this runs changes nothing; returns the reversal folder."""
    import shutil
    root = os.path.join(HERE, "..")
    for folder in ("examples/reversal", "examples/packing", "potentials"):
        target = os.path.join(work, "decks", folder)
        if os.path.exists(target):
            shutil.rmtree(target)
        shutil.copytree(os.path.join(root, folder), target)
    return os.path.join(work, "decks", "examples", "reversal")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 bench/kill_resume.py", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--work", default="/tmp/kill_resume", help="scratch folder")
    parser.add_argument("--out", default=os.path.join(HERE, "results", "kill_resume"),
                        help="output prefix (.csv, _columns.csv)")
    parser.add_argument("--delay", type=float, default=0.3,
                        help="seconds from the arming row to the kill")
    parser.add_argument("--protocol", choices=("default", "cheaper"), default="default",
                        help="cheaper: with the paper scale's fast pre-shear and rest until "
                             "still (CHEAPER)")
    args = parser.parse_args(argv)
    os.makedirs(args.work, exist_ok=True)
    global DECK, PROTOCOL
    PROTOCOL = CHEAPER if args.protocol == "cheaper" else []
    DECK = copy_decks(args.work)
    os.makedirs(os.path.dirname(args.out), exist_ok=True)

    reference, log, seconds = run(args.work, "full")
    print(f"uninterrupted (checkpoints on): {seconds:.0f} s", flush=True)
    plain, _, plain_seconds = run(args.work, "plain", ["-var", "checkpoint", "none"])
    print(f"uninterrupted (checkpoint none): {plain_seconds:.0f} s", flush=True)
    gens = len(re.findall(r"^in.reversal: checkpoint \d+ at step", open(log).read(), re.M))

    rows, per_column = [], []
    for k, (moment, phase, count) in enumerate(MOMENTS):
        name = f"kill{k + 1}"
        at, counts, gen = killed_run(args.work, name, phase, count,
                                     moment == "right after a checkpoint", args.delay)
        _, resumed_log, resumed_seconds = run(args.work, name, ["-var", "resume", "yes"],
                                              log=os.path.join(args.work, f"log.{name}.resumed"))
        text = open(resumed_log).read()
        found = re.search(r"continuing from checkpoint (\d+) \S+ at step (\d+), at (\w+), "
                          r"pass (\d+)", text)
        if "reversal: done" not in text or not found:
            raise RuntimeError(f"{name}: the resumed run did not finish ({resumed_log})")
        n_ref, n_res, lost, twice, diffs = compare(reference, os.path.join(args.work,
                                                                           f"{name}.dat"))
        written = "/".join(str(counts.get(p, 0)) for p in ("1", "2", "3"))
        worst = max(diffs.values()) if diffs else float("nan")
        rows.append(dict(kill=k + 1, moment=moment, killed_after_s=round(at, 2),
                         rows_at_kill_phase1_2_3=written, checkpoint=int(found.group(1)),
                         checkpoint_step=int(found.group(2)), resumed_at=found.group(3),
                         resumed_pass=int(found.group(4)), rows_reference=n_ref,
                         rows_resumed=n_res, rows_lost=lost, rows_twice=twice,
                         largest_abs_difference=worst,
                         columns_differing=" ".join(c for c, d in diffs.items() if d > 0) or "none",
                         resumed_run_s=round(resumed_seconds, 1)))
        per_column.append(dict(kill=k + 1, **diffs))
        print(f"kill {k + 1} ({moment}): rows {written} at the kill, resumed from checkpoint "
              f"{found.group(1)} ({found.group(3)}), lost {lost}, twice {twice}, "
              f"largest difference {worst:.3g}", flush=True)

    _, _, _, _, plain_diffs = compare(reference, plain)
    with open(args.out + ".csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    with open(args.out + "_columns.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(per_column[0]))
        writer.writeheader()
        writer.writerows(per_column)
        writer.writerow(dict(kill="checkpoint none vs on", **plain_diffs))
    print(f"\n{gens} checkpoints in the uninterrupted run; {seconds:.0f} s with them, "
          f"{plain_seconds:.0f} s without\n")
    print("| kill | moment | rows at the kill (phases 1/2/3) | resumed from | rows lost | "
          "rows twice | largest abs. difference, any column |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print(f"| {r['kill']} | {r['moment']} | {r['rows_at_kill_phase1_2_3']} | checkpoint "
              f"{r['checkpoint']} (step {r['checkpoint_step']}, {r['resumed_at']}) | "
              f"{r['rows_lost']} | {r['rows_twice']} | {r['largest_abs_difference']:.3g} |")
    differing = {c: d for c, d in plain_diffs.items() if d > 0}
    print(f"\ncheckpoint none against checkpoints on: {len(differing)} of {len(plain_diffs)} "
          f"columns differ, largest {max(plain_diffs.values()):.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
