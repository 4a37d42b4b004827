"""The slurm engine: DIR/<case>/job.sh, a Slurm job array of one task per realisation.

The script runs in.reversal with the words of runner.realisation_words (those
of the local engine), its seed the array task's id; it is written, not
submitted.  The lines at its top (modules, LAUNCH, LMP, DECKS) are the user's
to edit.  A task whose realisation finished already does nothing; the
realisations keep checkpoints as the local engine's do (engines.checkpoint_words),
and one whose checkpoint ckpt.r<seed>.state exists continues from it (-var
resume yes), its earlier log kept as log.r<seed>.<k>, so resubmitting the
script resumes what a wall-time limit or a node failure cut short.
"""

import os
import shlex
import stat

from . import engines, runner

SEED = "@SEED@"     # stands for the array task's seed while the words are built


def bash_word(word):
    """word quoted for bash, SEED in it expanded from $SEED."""
    return "${SEED}".join(shlex.quote(part) if part else "" for part in word.split(SEED)) or "''"


def bash_array(words):
    return " ".join(bash_word(w) for w in words)


def array_spec(seeds):
    """1-3,5 for [1, 2, 3, 5]."""
    seeds, parts, k = sorted(seeds), [], 0
    while k < len(seeds):
        j = k
        while j + 1 < len(seeds) and seeds[j + 1] == seeds[j] + 1:
            j += 1
        parts.append(str(seeds[k]) if j == k else f"{seeds[k]}-{seeds[j]}")
        k = j + 1
    return ",".join(parts)


def script(case, seeds, engine):
    """The text of the job array script of realisations seeds of case."""
    d = case["dir"]
    out = runner.output_words(d, SEED)
    images = runner.output_words(d, SEED, case.get("image_prefix"))[len(out):]
    deck = runner.deck_words(case["settings"], case["rate"], SEED, case.get("extra", ()))
    m = engine.ranks
    lines = [
        "#!/bin/bash",
        f"# Written by lubcontact.reversal --engine slurm: realisations {array_spec(seeds)} of",
        f"# {case['key']} (in.reversal, {m} MPI rank(s) each), one array task per realisation.",
        f"# Submit with: sbatch {shlex.quote(os.path.join(d, 'job.sh'))}",
        "# When every task has finished, the driver's command with --no-run averages,",
        "# draws and reports what they wrote. A task whose realisation finished does",
        "# nothing; one with a checkpoint continues from it (resubmit to resume).",
        f"#SBATCH --job-name=reversal-{case['key']}",
        f"#SBATCH --array={array_spec(seeds)}",
        f"#SBATCH --ntasks={m}",
        f"#SBATCH --output={os.path.join(d, 'slurm-%A_%a.out')}",
        "##SBATCH --time=24:00:00            # your site's limits and account, if it wants them",
        "##SBATCH --account=NAME",
        "",
        "# ---- edit for your site ------------------------------------------------",
        "# module load gcc openmpi           # the modules lmp_lubcontact was built with",
        "LAUNCH=${LAUNCH:-srun}              # what starts this task's ranks, e.g. srun or mpirun",
        f"LMP=${{LMP:-{shlex.quote(runner.launcher())}}}",
        f"DECKS=${{DECKS:-{shlex.quote(runner.deck_dir())}}}   # in.reversal and what it includes",
        "# -------------------------------------------------------------------------",
        "set -eu",
        'SEED=${SLURM_ARRAY_TASK_ID:?"run it as an array task (sbatch), or set SLURM_ARRAY_TASK_ID"}',
        f"CASE={shlex.quote(d)}",
        'LOG="$CASE/log.r$SEED"',
        "if [ -e \"$CASE/r$SEED.dat\" ] && grep -qs 'reversal: done' \"$LOG\"; then",
        f'  echo "realisation $SEED of {case["key"]} finished already ($LOG)"; exit 0',
        "fi",
        f"WORDS=({bash_array(out)})",
    ]
    if images:
        lines += [f'if [ "$SEED" = 1 ]; then WORDS+=({bash_array(images)}); fi']
    lines += [f"WORDS+=({bash_array(deck)})"]
    # the checkpoint words of engines.checkpoint_words, decided when the task starts
    keep = engine.checkpoints and engines.no_checkpoints_reason(case) is None
    if keep:
        every = ([] if engine.checkpoint_every is None else
                 ["-var", "checkpoint_every", str(engine.checkpoint_every)])
        lines += ['WORDS+=(-var checkpoint "$CASE/ckpt.r$SEED"'
                  + "".join(" " + w for w in every) + ")"]
        check = "WORDS+=(-var resume yes)"
    else:
        check = 'WORDS+=(-var checkpoint "$CASE/ckpt.r$SEED" -var resume yes)'
    lines += ['if [ -e "$CASE/ckpt.r$SEED.state" ]; then      # continue from the checkpoint',
              f"  {check}",
              '  k=1; while [ -e "$LOG.$k" ]; do k=$((k + 1)); done',
              '  if [ -e "$LOG" ]; then mv "$LOG" "$LOG.$k"; fi',
              "fi"]
    lines += ['cd "$DECKS"',
              'exec $LAUNCH "$LMP" -in in.reversal -log "$LOG" -screen none -nocite "${WORDS[@]}"',
              ""]
    return "\n".join(lines)


def write_scripts(tasks, engine):
    """DIR/<case>/job.sh of every case with realisations in [(case, seed)]; prints how to
    submit them."""
    by_case = {}
    for case, seed in tasks:
        by_case.setdefault(id(case), (case, []))[1].append(seed)
    for case, seeds in by_case.values():
        path = os.path.join(case["dir"], "job.sh")
        os.makedirs(case["dir"], exist_ok=True)
        with open(path, "w") as f:
            f.write(script(case, seeds, engine))
        os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR)
        print(f"reversal: wrote {path}: {len(seeds)} array task(s) of {engine.ranks} rank(s); "
              f"edit its top lines, then submit it: sbatch {shlex.quote(path)}", flush=True)
    if not by_case:
        print("reversal: --engine slurm: every realisation has finished; nothing to write",
              flush=True)
