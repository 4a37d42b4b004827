"""How the driver's realisations run: the engines local, partition and slurm.

Every engine runs in.reversal with the same -var words per realisation
(runner.realisation_words) and M ranks each (--ranks-per-realisation):

* local: J realisations at once on this machine, each one lmp_lubcontact
  process (mpirun -np M lmp_lubcontact when M > 1);
* partition: one launch of LAMMPS's multi-partition mode per K realisations of
  a case, mpirun -np K*M lmp_lubcontact -partition KxM -in <wrapper>: the
  wrapper, written into the case's folder, gives each partition its own values
  (seed, output paths, log, checkpoint prefix) as world-style variables, switches
  the log and includes in.reversal, whose index definitions of those names then
  do nothing (LAMMPS ignores an index variable that exists);
* slurm: DIR/<case>/job.sh, a job array of one task per realisation, written and
  not submitted; --no-run afterwards averages, draws and reports what it wrote.

Checkpoints (deck variables checkpoint, checkpoint_every, resume): by default
realisation seed keeps them under DIR/ckpt.r<seed>, every checkpoint_every steps
of the deck's default or of --checkpoint-every STEPS (--no-checkpoints: none;
nor for what the deck cannot checkpoint, UNCHECKPOINTABLE); on --resume one
whose DIR/ckpt.r<seed>.state exists continues from it (-var resume yes), its
earlier log kept as log.r<seed>.<k>.  A case with branch_from (a folder) starts each
seed from that folder's ckpt.r<seed> (-var branch_from; local: once that run has ended).
"""

import concurrent.futures
import os
import re
import shlex
import subprocess
import time

from . import runner

ENGINES = ("local", "partition", "slurm")
LOG_VAR = "lubcontact_log"      # the wrapper's world variable of the partitions' logs


# what in.reversal cannot checkpoint (it stops with a checkpoint prefix and says why):
# the realisations of a case with one of these -var values run without checkpoints
UNCHECKPOINTABLE = (("control", "stress"), ("sampling", "print"), ("model", "stock"))
# deck variables of the checkpoints that only the engine passes (--override refuses them;
# stop_after and branch_from make the restart protocol's trunks and branches)
ENGINE_VARS = ("checkpoint", "checkpoint_every", "resume", "stop_after", "branch_from")


class Engine:
    """kind (ENGINES), jobs (local: realisations at once; partition: partitions per
    launch), ranks (per realisation), mpirun (words launching N ranks, N appended),
    checkpoints (whether the realisations keep checkpoints), checkpoint_every (steps,
    or None: the deck's default), print_command (print, do not run)."""

    def __init__(self, kind="local", jobs=1, ranks=1, mpirun=("mpirun", "-np"),
                 checkpoint_every=None, print_command=False, checkpoints=True):
        self.kind, self.jobs, self.ranks, self.mpirun = kind, jobs, ranks, list(mpirun)
        self.checkpoint_every, self.print_command = checkpoint_every, print_command
        self.checkpoints = checkpoints

    @property
    def runs_nothing(self):
        """Whether it only writes scripts or prints commands."""
        return self.kind == "slurm" or self.print_command


def describe(engine):
    """How the engine runs them, for the driver's first line."""
    each = f"{engine.ranks} rank(s) each"
    if engine.kind == "slurm":
        return f"engine slurm (a job array), {each}"
    if engine.kind == "partition":
        return f"engine partition, {engine.jobs} per launch, {each}"
    return f"{engine.jobs} at once, {each}" if engine.ranks > 1 else f"{engine.jobs} at once"


def add_arguments(parser):
    parser.add_argument("--engine", choices=ENGINES, default="local",
                        help="how the realisations run: local (default: --jobs at once on this "
                             "machine), partition (one mpirun of LAMMPS's -partition mode per "
                             "--jobs realisations of a case) or slurm (writes DIR/<case>/job.sh, "
                             "a job array of one task per realisation, and does not submit it)")
    parser.add_argument("--ranks-per-realisation", type=int, default=1, metavar="M",
                        help="MPI ranks of each realisation (default 1; local runs mpirun -np M "
                             "per realisation when M > 1)")
    parser.add_argument("--ranks", type=int, default=None, metavar="P",
                        help="ranks of the local pool or of one partition launch in all: "
                             "--jobs is then P/M")
    parser.add_argument("--mpirun", default="mpirun -np", metavar="WORDS",
                        help="what launches N ranks, N appended (default 'mpirun -np'; "
                             "e.g. 'srun -n' or 'mpirun --oversubscribe -np')")
    parser.add_argument("--print-command", action="store_true",
                        help="print the command(s) the engine would run (partition: and write "
                             "its wrapper deck), for a job script, and run nothing")
    parser.add_argument("--checkpoint-every", type=int, default=None, metavar="STEPS",
                        help="steps between checkpoints (default: in.reversal's "
                             "checkpoint_every). Every realisation keeps a checkpoint "
                             "DIR/<case>/ckpt.r<seed>, written at its phase boundaries and "
                             "every STEPS steps (at the next output point), and --resume "
                             "continues a killed one from it; control stress, sampling print "
                             "and model stock run without. A run with checkpoints is bitwise "
                             "reproducible with checkpoints at the same steps, not against "
                             "one without (each checkpoint moves the positions by round-off)")
    parser.add_argument("--no-checkpoints", action="store_true",
                        help="the realisations keep no checkpoints (--resume still continues "
                             "from one that exists)")


def from_args(args, parser):
    """The Engine of the parsed options; sets args.jobs; parser.error on bad input."""
    m = args.ranks_per_realisation
    if m < 1:
        parser.error(f"--ranks-per-realisation {m}: expected 1 or more ranks")
    if args.ranks is not None:
        if args.ranks < 1 or args.ranks % m:
            parser.error(f"--ranks {args.ranks}: expected a multiple of --ranks-per-realisation "
                         f"{m} (partitions of {m} ranks each)")
        if args.jobs is not None and args.jobs * m != args.ranks:
            parser.error(f"--ranks {args.ranks} is not --jobs {args.jobs} times "
                         f"--ranks-per-realisation {m}; give one of --jobs and --ranks")
        args.jobs = args.ranks // m
    if args.jobs is None:
        args.jobs = max(1, (os.cpu_count() or 1) // m)
    if args.jobs < 1:
        parser.error(f"--jobs {args.jobs}: expected 1 or more")
    if args.checkpoint_every is not None and args.checkpoint_every < 1:
        parser.error(f"--checkpoint-every {args.checkpoint_every}: expected steps > 0")
    if args.print_command and args.no_run:
        parser.error("--print-command prints the runs' commands: it takes no --no-run")
    if args.checkpoint_every is not None and args.no_checkpoints:
        parser.error(f"--checkpoint-every {args.checkpoint_every} sets the steps between "
                     "checkpoints: it takes no --no-checkpoints")
    for name, value in getattr(args, "override", ()):
        if name in ENGINE_VARS:
            parser.error(f"--override {name} {value}: the engine sets {name} itself "
                         "(--checkpoint-every STEPS, --no-checkpoints, --resume; stop_after and "
                         "branch_from: the restart protocol's trunks and branches)")
    mpirun = shlex.split(args.mpirun)
    if not mpirun:
        parser.error("--mpirun: expected the words launching N ranks, e.g. 'mpirun -np'")
    return Engine(args.engine, args.jobs, m, mpirun, args.checkpoint_every, args.print_command,
                  checkpoints=not args.no_checkpoints)


def deck_path():
    return os.path.join(runner.DECK_DIR, "in.reversal")


def deck_defaults():
    """{name: value} of the index variables of in.reversal."""
    found = {}
    with open(deck_path()) as f:
        for line in f:
            m = re.match(r"\s*variable\s+(\w+)\s+index\s+(.*)", line)
            if m:
                value = shlex.split(m.group(2), comments=True)
                found.setdefault(m.group(1), value[0] if value else "")
    return found


def no_checkpoints_reason(case):
    """The -var of case that in.reversal cannot checkpoint ("model stock", ...), or None."""
    variables = runner.identity(list(case.get("extra", ())))["variables"]    # the -var of
    # the scale's settings (runner.deck_words) name none of these
    defaults = deck_defaults()
    for name, value in UNCHECKPOINTABLE:
        if variables.get(name, defaults.get(name)) == value:
            return f"{name} {value}"
    return None


def checkpoint_prefix(case_dir, seed):
    return os.path.join(case_dir, f"ckpt.r{seed}")


def resumes(case, seed, resume):
    """Whether realisation seed of case continues from its checkpoint (on --resume, when
    its DIR/ckpt.r<seed>.state exists)."""
    return bool(resume) and os.path.exists(checkpoint_prefix(case["dir"], seed) + ".state")


def checkpoint_words(case, seed, engine, resume):
    """The checkpoint -var words of realisation seed of case (the shared contract's names).
    A case with branch_from (the folder of a run stopped with stop_after pre_shear) starts
    from that folder's ckpt.r<seed> (-var branch_from), unless it continues from its own."""
    prefix = checkpoint_prefix(case["dir"], seed)
    again = resumes(case, seed, resume)
    keep = engine.checkpoints and no_checkpoints_reason(case) is None
    branch = [] if again or not case.get("branch_from") else \
        ["-var", "branch_from", checkpoint_prefix(case["branch_from"], seed)]
    if not keep and not again:
        return branch
    words = ["-var", "checkpoint", prefix]
    if keep and engine.checkpoint_every is not None:
        words += ["-var", "checkpoint_every", str(engine.checkpoint_every)]
    return words + (["-var", "resume", "yes"] if again else branch)


def keep_log(case_dir, seed):
    """Rename log.r<seed> to the first free log.r<seed>.<k> (a run resumed from a checkpoint
    starts a new log)."""
    log = os.path.join(case_dir, f"log.r{seed}")
    k = 1
    while os.path.exists(f"{log}.{k}"):
        k += 1
    if os.path.exists(log):
        os.rename(log, f"{log}.{k}")


def task_words(case, seed, engine, resume):
    """(-var words, log path) of realisation seed of case; a run resumed from a checkpoint
    keeps its earlier log (keep_log) unless the engine runs nothing."""
    ckpt = checkpoint_words(case, seed, engine, resume)
    if "resume" in ckpt and not engine.runs_nothing:
        keep_log(case["dir"], seed)
    words = runner.realisation_words(case["settings"], case["rate"], seed, case["dir"],
                                     list(case.get("extra", ())) + ckpt,
                                     case.get("image_prefix") if seed == 1 else None)
    return words, os.path.join(case["dir"], f"log.r{seed}")


def launch(tasks, engine, resume=False):
    """Run [(case, seed)] with engine; yields (key, seed, table path, wall seconds) as each
    finishes (nothing for an engine that runs nothing)."""
    if engine.kind == "slurm":
        from .slurm import write_scripts
        write_scripts(tasks, engine)
        return iter(())
    if engine.kind == "partition":
        return run_partitions(tasks, engine, resume)
    if engine.print_command:
        for case, seed in tasks:
            words, log = task_words(case, seed, engine, resume)
            print(shell_line(local_launch(engine) + runner.deck_command("in.reversal", log, words)))
        return iter(())
    return run_local(tasks, engine, resume)


def local_launch(engine):
    return engine.mpirun + [str(engine.ranks)] if engine.ranks > 1 else []


def run_local(tasks, engine, resume):
    """The local pool, engine.jobs at a time, the first task of tasks' order that can start
    first: a branch (case branch_from) once its trunk among tasks has finished (not at all
    if the trunk failed).  The realisations that failed or stopped before their end are
    named together, with the deck's last message of each, once the others have run."""
    launch_words = local_launch(engine)
    more = dict(launch=launch_words) if launch_words else {}    # runner.run_one's default
    trunks = [runner.trunk_of(tasks, k) for k in range(len(tasks))]
    state = ["waiting"] * len(tasks)        # then running, done or failed
    failed = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=engine.jobs) as pool:
        futures = {}

        def start_ready():
            for k, (case, seed) in enumerate(tasks):
                j = trunks[k]
                if state[k] != "waiting" or (j is not None and state[j] in ("waiting", "running")):
                    continue
                if j is not None and state[j] == "failed":
                    state[k] = "failed"
                    failed.append(f"{os.path.join(case['dir'], f'log.r{seed}')}: not run, its "
                                  f"trunk {os.path.join(tasks[j][0]['dir'], f'log.r{seed}')} "
                                  "did not finish")
                    continue
                if len(futures) >= engine.jobs:
                    continue        # marks the branches of failed trunks all the same
                if "resume" in checkpoint_words(case, seed, engine, resume):
                    keep_log(case["dir"], seed)
                words = list(case.get("extra", ())) + checkpoint_words(case, seed, engine, resume)
                futures[pool.submit(runner.run_one, case["settings"], case["rate"], seed,
                                    case["dir"], words,
                                    case.get("image_prefix") if seed == 1 else None,
                                    **more)] = k
                state[k] = "running"

        start_ready()
        while futures:
            done, _ = concurrent.futures.wait(futures,
                                              return_when=concurrent.futures.FIRST_COMPLETED)
            for future in done:
                k = futures.pop(future)
                try:
                    seed, out, wall = future.result()
                except runner.Failed as failure:
                    state[k] = "failed"
                    failed.append(str(failure))
                    continue
                state[k] = "done"
                yield tasks[k][0]["key"], seed, out, wall
            start_ready()
    if failed:
        raise SystemExit("reversal: these realisations did not finish (--resume runs them "
                         "again, from their checkpoints where they have one):\n  "
                         + "\n  ".join(failed))


def shell_line(words, cwd=None):
    """words as one shell command line, started in cwd (default: the decks' folder)."""
    return f"cd {shlex.quote(cwd or runner.deck_dir())} && " + shlex.join(words)


# ---------------------------------------------------------------------------
# partition


def lammps_word(value):
    """value as one word of a LAMMPS input line, quoted when it has to be (no $ expanded)."""
    if value and not re.search(r"[\s'\"#$&]", value):
        return value
    for quote in ('"', "'", '"""'):
        if quote not in value:
            return quote + value + quote
    raise SystemExit(f"reversal: --engine partition: cannot quote {value!r} for LAMMPS")


def var_pairs(words):
    """{name: value} of -var words (the first of a name, as LAMMPS takes it), in order;
    SystemExit if there is any other word."""
    pairs, k = {}, 0
    while k < len(words):
        if words[k] != "-var" or k + 2 >= len(words):
            raise SystemExit(f"reversal: --engine partition: word {words[k]!r} is no -var NAME "
                             "VALUE; it cannot go to one partition only")
        pairs.setdefault(words[k + 1], words[k + 2])
        k += 3
    return pairs


def partition_groups(tasks, size):
    """tasks in launches of up to size realisations, each of one case."""
    groups = []
    for case, seed in tasks:
        if groups and len(groups[-1]) < size and groups[-1][0][0] is case:
            groups[-1].append((case, seed))
        else:
            groups.append([(case, seed)])
    return groups


def partition_launch(group, engine, resume):
    """(command, wrapper path, wrapper text) of one launch: the realisations of group, one
    per partition."""
    per_task = [task_words(case, seed, engine, resume) for case, seed in group]
    pairs = [var_pairs(words) for words, _ in per_task]
    defaults = deck_defaults()
    names = []
    for p in pairs:
        names += [n for n in p if n not in names]
    common, world = [], []
    for name in names:
        if any(name not in p for p in pairs) and name not in defaults:
            raise SystemExit(f"reversal: --engine partition: -var {name} is given to some "
                             "realisations only and in.reversal has no default for it")
        values = [p.get(name, defaults.get(name)) for p in pairs]
        if len(set(values)) == 1:
            common += ["-var", name, values[0]]
        else:
            world.append((name, values))
    world.append((LOG_VAR, [log for _, log in per_task]))
    seeds = [seed for _, seed in group]
    case = group[0][0]
    wrapper = os.path.join(case["dir"], f"in.partition.r{seeds[0]}"
                           + (f"-{seeds[-1]}" if len(seeds) > 1 else ""))
    lines = [f"# written by lubcontact.reversal --engine partition: realisations {seeds} of "
             f"{case['key']}, one per partition (-partition {len(group)}x{engine.ranks})"]
    lines += [f"variable {name} world " + " ".join(lammps_word(v) for v in values)
              for name, values in world]
    lines += [f"log ${{{LOG_VAR}}}", "include in.reversal", ""]
    command = (engine.mpirun + [str(len(group) * engine.ranks), runner.launcher(),
                                "-partition", f"{len(group)}x{engine.ranks}", "-in", wrapper,
                                "-log", "none", "-screen", "none", "-plog", "none",
                                "-pscreen", "none", "-nocite"] + common)
    return command, wrapper, "\n".join(lines)


def run_partitions(tasks, engine, resume):
    failed = []
    for group in partition_groups(tasks, engine.jobs):
        command, wrapper, text = partition_launch(group, engine, resume)
        os.makedirs(os.path.dirname(wrapper), exist_ok=True)
        with open(wrapper, "w") as f:
            f.write(text)
        if engine.print_command:
            print(shell_line(command))
            continue
        start = time.time()
        code = subprocess.run(command, cwd=runner.deck_dir()).returncode
        wall = time.time() - start
        for case, seed in group:
            if runner.finished(case["dir"], seed):
                yield case["key"], seed, os.path.join(case["dir"], f"r{seed}.dat"), wall
            else:
                log = os.path.join(case["dir"], f"log.r{seed}")
                failed.append(f"{log} (exit code {code} of {shell_line(command)}): "
                              f"{runner.deck_message(log)}")
    if failed:
        raise SystemExit("reversal: --engine partition: these realisations did not finish "
                         "(--resume runs them again, from their checkpoints where they have "
                         "one):\n  " + "\n  ".join(failed))
