"""The driver's engines (lubcontact.reversal --engine local|partition|slurm): the same
tables from each, their commands and scripts, checkpoints by the shared contract,
and bad input refused before anything is written."""

import json
import os
import re
import subprocess
import sys
import threading
import time

import pytest

from conftest import REPO, subprocess_env
from lubcontact import reversal
from lubcontact.reversal import engines, runner, slurm

# a protocol of seconds at N 120 (the tiny run of test_reversal.py), one rate
TINY = ["--override", "rates", "0.01", "--override", "N", "120", "--override", "pre_strain", "0.3",
        "--override", "rest_strain", "0.05", "--override", "post_strain", "0.3",
        "--override", "npoints", "4", "--override", "per_decade", "2"]


def driver(args):
    """The driver in a child process (whose mpirun children must not see this process's
    MPI, conftest.subprocess_env); returns its output."""
    env = dict(subprocess_env(), PYTHONPATH=os.path.join(REPO, "python"))
    return subprocess.run([sys.executable, "-m", "lubcontact.reversal"] + args, env=env,
                          check=True, capture_output=True, text=True).stdout


def outputs(case_dir, realisations):
    """{name: bytes} of every realisation's table and PDF(h) snapshots, and its words."""
    names = [f"{p}r{s}{x}" for s in range(1, realisations + 1)
             for p, x in (("", ".dat"), ("pdf_", "_steady.dat"), ("pdf_", "_rest.dat"),
                          ("pdf_", "_reversed.dat"), ("words.", ".json"))]
    return {n: open(os.path.join(case_dir, n), "rb").read() for n in names}


def run_job_script(path, seeds, launch):
    for seed in seeds:
        env = dict(subprocess_env(), SLURM_ARRAY_TASK_ID=str(seed), LAUNCH=launch)
        subprocess.run(["bash", path], env=env, check=True)


@pytest.mark.ranks
@pytest.mark.parametrize("ranks,realisations", [(1, 2), (2, 1)])
def test_three_engines_give_the_same_tables_bitwise(tmp_path, ranks, realisations):
    common = TINY + ["--realisations", str(realisations), "--ranks-per-realisation", str(ranks)]
    jobs = ["--jobs", str(2 // ranks)]
    got = {}
    driver(["--out", str(tmp_path / "local")] + common + jobs)
    got["local"] = outputs(tmp_path / "local/gdot_0.01", realisations)
    driver(["--out", str(tmp_path / "partition"), "--engine", "partition"] + common + jobs)
    got["partition"] = outputs(tmp_path / "partition/gdot_0.01", realisations)
    # the command --print-command prints is the one the engine runs
    printed = driver(["--out", str(tmp_path / "printed"), "--engine", "partition",
                      "--print-command"] + common + jobs)
    printed = [line for line in printed.splitlines() if line.startswith("cd ")]
    assert len(printed) == realisations if ranks == 2 else len(printed) == 1
    assert f"-partition {2 // ranks}x{ranks}" in printed[0] and " -np 2 " in printed[0]
    assert not (tmp_path / "printed/gdot_0.01/r1.dat").exists()
    for line in printed:
        subprocess.run(line, shell=True, check=True, env=subprocess_env())
    got["printed"] = outputs(tmp_path / "printed/gdot_0.01", realisations)
    driver(["--out", str(tmp_path / "printed"), "--no-run"] + common)
    assert (tmp_path / "printed/report.md").exists()
    driver(["--out", str(tmp_path / "slurm"), "--engine", "slurm"] + common)
    job = tmp_path / "slurm/gdot_0.01/job.sh"
    subprocess.run(["bash", "-n", str(job)], check=True)
    assert f"#SBATCH --array={slurm.array_spec(range(1, realisations + 1))}\n" in job.read_text()
    run_job_script(str(job), range(1, realisations + 1), "env" if ranks == 1 else "mpirun -np 2")
    got["slurm"] = outputs(tmp_path / "slurm/gdot_0.01", realisations)
    for name in got["local"]:
        for engine in ("partition", "printed", "slurm"):
            left, right = got["local"][name], got[engine][name]
            if name.startswith("words."):
                assert json.loads(left) == json.loads(right), (engine, name)
            else:
                assert left == right, (engine, name)
    for engine in got:
        log = (tmp_path / engine / "gdot_0.01/log.r1").read_text()
        assert "reversal: done" in log and f" on {ranks} procs for " in log, engine
    # what the tasks wrote is averaged, drawn and reported by --no-run
    driver(["--out", str(tmp_path / "slurm"), "--no-run"] + common)
    assert (tmp_path / "slurm/report.md").exists()


def test_partition_wrapper_gives_each_partition_its_own_values(tmp_path, capsys):
    args = ["--out", str(tmp_path), "--engine", "partition", "--print-command", "--jobs", "3",
            "--realisations", "4", "--ranks-per-realisation", "2",
            "--mpirun", "srun -n"] + TINY
    reversal.main(args + ["--override", "pair_options", "series paper"])
    lines = [line for line in capsys.readouterr().out.splitlines() if line.startswith("cd ")]
    assert len(lines) == 2          # realisations 1-3, then 4
    assert " srun -n 6 " in lines[0] and "-partition 3x2" in lines[0]
    assert " srun -n 2 " in lines[1] and "-partition 1x2" in lines[1]
    assert "-var pair_options 'series paper'" in lines[0]    # the same for all: command line
    wrapper = (tmp_path / "gdot_0.01/in.partition.r1-3").read_text().splitlines()
    d = tmp_path / "gdot_0.01"
    assert "variable seed world 1 2 3" in wrapper
    assert f"variable out world {d}/r1.dat {d}/r2.dat {d}/r3.dat" in wrapper
    # realisation 1 renders the snapshots; the others take the deck's default
    assert "variable images world yes no no" in wrapper
    assert wrapper[-2:] == ["log ${lubcontact_log}", "include in.reversal"]
    # checkpoints by default: each partition its own prefix
    assert f"variable checkpoint world {d}/ckpt.r1 {d}/ckpt.r2 {d}/ckpt.r3" in wrapper
    assert "checkpoint_every" not in lines[0] and not any("resume" in w for w in wrapper)
    # --resume: only a realisation with a checkpoint continues from it; the log is left
    (d / "ckpt.r2.state").write_text("")
    (d / "log.r2").write_text("killed\n")
    reversal.main(args + ["--resume", "--checkpoint-every", "900"])
    wrapper = (tmp_path / "gdot_0.01/in.partition.r1-3").read_text().splitlines()
    assert "variable resume world no yes no" in wrapper
    assert "-var checkpoint_every 900" in capsys.readouterr().out
    assert (d / "log.r2").read_text() == "killed\n" and not (d / "log.r2.1").exists()
    assert (tmp_path / "gdot_0.01/in.partition.r4").exists()
    assert not (d / "r1.dat").exists()
    assert engines.lammps_word("/a b/c") == '"/a b/c"'
    assert engines.lammps_word('say "x" $y') == "'say \"x\" $y'"
    assert engines.lammps_word("") == '""'


def test_the_decks_define_what_the_wrapper_sets_with_index_only():
    # LAMMPS ignores an index definition of a variable that exists (the wrapper's world
    # variable); a definition of another style, or a delete, would undo the wrapper's
    import glob
    folder = os.path.dirname(engines.deck_path())
    texts = [open(p).read() for p in glob.glob(os.path.join(folder, "*"))
             + [os.path.join(folder, "..", "packing", "in.packing")] if os.path.isfile(p)]
    for name in ("seed", "out", "pdf_prefix", "images", "image_prefix", "checkpoint", "resume",
                 "checkpoint_every"):
        styles = {m for t in texts for m in re.findall(r"variable\s+" + name + r"\s+(\w+)", t)}
        assert styles <= {"index"}, (name, styles)
    assert {"seed", "out", "pdf_prefix", "images", "image_prefix"} <= set(engines.deck_defaults())


@pytest.mark.parametrize("words,message", [
    (["--engine", "cluster"], "invalid choice: 'cluster'"),
    (["--ranks", "3", "--ranks-per-realisation", "2"], "--ranks 3: expected a multiple"),
    (["--ranks", "4", "--jobs", "3", "--ranks-per-realisation", "2"], "is not --jobs 3 times"),
    (["--ranks-per-realisation", "0"], "--ranks-per-realisation 0: expected 1 or more"),
    (["--print-command", "--no-run"], "takes no --no-run"),
    (["--checkpoint-every", "0"], "--checkpoint-every 0: expected steps > 0"),
    (["--mpirun", ""], "--mpirun: expected"),
    (["--checkpoint-every", "100", "--no-checkpoints"], "takes no --no-checkpoints"),
    (["--override", "checkpoint", "x"], "--override checkpoint x: the engine sets checkpoint"),
    (["--override", "resume", "yes"], "--override resume yes: the engine sets resume"),
    (["--override", "stop_after", "pre_shear"],
     "--override stop_after pre_shear: the engine sets stop_after"),
    (["--override", "branch_from", "x"], "--override branch_from x: the engine sets branch_from"),
])
def test_bad_engine_input_is_refused_before_anything_is_written(tmp_path, capsys, words,
                                                                message):
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as refused:
        reversal.main(["--out", str(out)] + words + TINY)
    assert refused.value.code == 2 and message in capsys.readouterr().err
    assert not out.exists()


def test_checkpoint_words_follow_the_shared_contract(tmp_path, monkeypatch):
    d = str(tmp_path)
    case = dict(key="k", dir=d, settings=reversal.SCALES["quick"], rate=0.01)
    plain, every = engines.Engine(), engines.Engine(checkpoint_every=500)
    off = engines.Engine(checkpoints=False)
    prefix = os.path.join(d, "ckpt.r3")
    # checkpoints by default, at the deck's checkpoint_every unless given
    assert engines.checkpoint_words(case, 3, plain, resume=True) == ["-var", "checkpoint", prefix]
    assert engines.checkpoint_words(case, 3, off, resume=True) == []
    assert engines.checkpoint_words(case, 3, every, resume=True) == \
        ["-var", "checkpoint", prefix, "-var", "checkpoint_every", "500"]
    # what the deck cannot checkpoint runs without
    for words in (["-var", "model", "stock"], ["-var", "sampling", "print"],
                  ["-var", "control", "stress"]):
        assert engines.checkpoint_words(dict(case, extra=words), 3, every, True) == [], words
    assert engines.no_checkpoints_reason(dict(case, extra=["-var", "model", "stock"])) == \
        "model stock"
    assert engines.no_checkpoints_reason(case) is None
    open(prefix + ".state", "w").close()
    assert engines.checkpoint_words(case, 3, every, resume=False)[-2:] == \
        ["checkpoint_every", "500"]
    assert engines.checkpoint_words(case, 3, every, resume=True)[-3:] == ["-var", "resume", "yes"]
    # --no-checkpoints: a checkpoint that exists is still continued from
    assert engines.checkpoint_words(case, 3, off, resume=True) == \
        ["-var", "checkpoint", prefix, "-var", "resume", "yes"]
    # they do not change what is simulated
    words = runner.deck_words(reversal.SCALES["quick"], 0.01, 3)
    assert runner.identity(words + engines.checkpoint_words(case, 3, every, True)
                           + ["-var", "checkpoint_quit", "2"]) == runner.identity(words)
    # the local engine passes them, and a resumed run keeps the log it continues
    (tmp_path / "log.r3").write_text("first part\n")
    (tmp_path / "log.r3.1").write_text("older\n")
    seen = []

    def run_one(settings, rate, seed, outdir, extra=(), image_prefix=None):
        seen.append(list(extra))
        return seed, os.path.join(outdir, f"r{seed}.dat"), 0.0

    monkeypatch.setattr(runner, "run_one", run_one)
    list(engines.launch([(case, 3)], every, resume=True))
    assert seen[0][-3:] == ["-var", "resume", "yes"]
    assert (tmp_path / "log.r3.2").read_text() == "first part\n"
    assert not (tmp_path / "log.r3").exists()


def test_slurm_script_resumes_from_a_checkpoint_and_skips_what_finished(tmp_path, capsys):
    # the script's words without LAMMPS: LMP is a script that writes them down
    fake = tmp_path / "fake_lmp"
    fake.write_text('#!/bin/sh\nprintf "%s\\n" "$@" > "$WORDS_TO"\n')
    fake.chmod(0o755)
    out = tmp_path / "out"
    reversal.main(["--out", str(out), "--engine", "slurm", "--realisations", "5",
                   "--checkpoint-every", "700", "--ranks-per-realisation", "4"] + TINY)
    job = out / "gdot_0.01/job.sh"
    text = job.read_text()
    assert "#SBATCH --array=1-5" in text and "#SBATCH --ntasks=4" in text
    assert "LAUNCH=${LAUNCH:-srun}" in text and "sbatch " + str(job) in capsys.readouterr().out
    assert 'WORDS+=(-var checkpoint "$CASE/ckpt.r$SEED" -var checkpoint_every 700)' in text

    def words(seed):
        env = dict(subprocess_env(), SLURM_ARRAY_TASK_ID=str(seed), LAUNCH="env",
                   LMP=str(fake), WORDS_TO=str(tmp_path / f"words{seed}"))
        subprocess.run(["bash", str(job)], env=env, check=True)
        return (tmp_path / f"words{seed}").read_text().split("\n")[:-1]

    d = out / "gdot_0.01"
    first = words(2)
    assert first[first.index("-log") + 1] == str(d / "log.r2")
    assert ["-var", "checkpoint", str(d / "ckpt.r2"), "-var", "checkpoint_every", "700"] == \
        first[-6:]
    # the words are the local engine's
    case = reversal.cli.figure1_cases(dict(reversal.SCALES["quick"], rates=(0.01,), N=120,
                                           pre_strain=0.3, rest_strain=0.05, post_strain=0.3,
                                           npoints=4, per_decade=2), str(out), [])[0]
    local, _ = engines.task_words(case, 2, engines.Engine(checkpoint_every=700), False)
    assert first[first.index("-nocite") + 1:] == local
    (d / "ckpt.r2.state").write_text("")
    (d / "log.r2").write_text("killed\n")
    again = words(2)
    assert again[-3:] == ["-var", "resume", "yes"] and (d / "log.r2.1").read_text() == "killed\n"
    # a finished realisation is not run again
    (d / "r2.dat").write_text("# phase strain s\n1 0.5 1.0\n")
    (d / "log.r2").write_text("reversal: done\n")
    os.remove(tmp_path / "words2")
    words_file = tmp_path / "words2"
    env = dict(subprocess_env(), SLURM_ARRAY_TASK_ID="2", LAUNCH="env", LMP=str(fake),
               WORDS_TO=str(words_file))
    done = subprocess.run(["bash", str(job)], env=env, check=True, capture_output=True, text=True)
    assert "finished already" in done.stdout and not words_file.exists()
    # --resume writes the array of what has not finished
    reversal.main(["--out", str(out), "--engine", "slurm", "--realisations", "5", "--resume"]
                  + TINY)
    assert "#SBATCH --array=1,3-5" in job.read_text()
    # checkpoints by default, at the deck's checkpoint_every; none with --no-checkpoints
    assert 'WORDS+=(-var checkpoint "$CASE/ckpt.r$SEED")\n' in job.read_text()
    reversal.main(["--out", str(out), "--engine", "slurm", "--realisations", "5",
                   "--no-checkpoints"] + TINY)
    assert 'WORDS+=(-var checkpoint "$CASE/ckpt.r$SEED" -var resume yes)' in job.read_text()
    assert 'WORDS+=(-var checkpoint "$CASE/ckpt.r$SEED")' not in job.read_text()
    assert slurm.array_spec([1, 2, 3, 5, 7, 8]) == "1-3,5,7-8"


def test_help_names_the_engines():
    text = subprocess.run([sys.executable, "-m", "lubcontact.reversal", "--help"],
                          capture_output=True, text=True, check=True,
                          env=dict(os.environ, COLUMNS="200")).stdout
    for flag in ("--engine {local,partition,slurm}", "--ranks-per-realisation M",
                 "--print-command", "--checkpoint-every STEPS", "--ranks P", "--mpirun WORDS",
                 "--no-checkpoints"):
        assert flag in text


def test_local_print_command_is_mpirun_per_realisation(tmp_path, capsys):
    reversal.main(["--out", str(tmp_path), "--print-command", "--ranks-per-realisation", "2",
                   "--jobs", "1", "--realisations", "2"] + TINY)
    lines = [line for line in capsys.readouterr().out.splitlines() if line.startswith("cd ")]
    assert len(lines) == 2 and all(" && mpirun -np 2 " in line for line in lines)
    d = tmp_path / "gdot_0.01"
    assert f"-in in.reversal -log {d}/log.r2 -screen none -nocite -var out {d}/r2.dat" in lines[1]
    assert lines[1].endswith(f" -var set base -var checkpoint {d}/ckpt.r2")
    assert not (d / "r1.dat").exists() and (d / "words.r1.json").exists()



def test_a_branch_starts_from_its_trunk_once_the_trunk_has_finished(tmp_path, monkeypatch):
    settings = reversal.SCALES["quick"]
    trunk = dict(key="trunk", dir=str(tmp_path / "trunk"), settings=settings, rate=0.01,
                 extra=["-var", "stop_after", "pre_shear"])
    branches = [dict(key=k, dir=str(tmp_path / k), settings=settings, rate=0.01,
                     branch_from=trunk["dir"]) for k in ("a", "b")]
    engine = engines.Engine(jobs=2)
    # the branch_from words: the trunk's checkpoint of the same seed, until it has its own
    assert engines.checkpoint_words(branches[0], 2, engine, resume=True) == \
        ["-var", "checkpoint", os.path.join(branches[0]["dir"], "ckpt.r2"),
         "-var", "branch_from", os.path.join(trunk["dir"], "ckpt.r2")]
    os.makedirs(branches[0]["dir"])
    open(os.path.join(branches[0]["dir"], "ckpt.r2.state"), "w").close()
    assert engines.checkpoint_words(branches[0], 2, engine, resume=True)[-3:] == \
        ["-var", "resume", "yes"]
    assert "branch_from" not in engines.checkpoint_words(branches[0], 2, engine, True)
    os.remove(os.path.join(branches[0]["dir"], "ckpt.r2.state"))
    # where it starts from does not change what is simulated
    assert runner.identity(["-var", "branch_from", "x"]) == runner.identity([])
    events, lock = [], threading.Lock()

    def run_one(settings, rate, seed, outdir, extra=(), image_prefix=None):
        with lock:
            events.append(("start", outdir, seed))
        time.sleep(0.05)
        with lock:
            events.append(("end", outdir, seed))
        if outdir == trunk["dir"] and seed == 2:
            raise runner.Failed(f"{outdir}/log.r2 (exit code 1): killed")
        return seed, os.path.join(outdir, f"r{seed}.dat"), 0.0

    monkeypatch.setattr(runner, "run_one", run_one)
    tasks = [(case, seed) for seed in (1, 2) for case in [trunk] + branches]
    got = []
    with pytest.raises(SystemExit) as failed:
        for key, seed, _, _ in engines.launch(tasks, engine, resume=True):
            got.append((key, seed))
    # the trunks of seeds 1 and 2 first, two at a time; each branch after its trunk's end
    assert [e[1:] for e in events[:2]] == [(trunk["dir"], 1), (trunk["dir"], 2)]
    for b in branches:
        assert events.index(("start", b["dir"], 1)) > events.index(("end", trunk["dir"], 1))
        assert ("start", b["dir"], 2) not in events     # its trunk failed: not run
        assert f"{b['dir']}/log.r2: not run, its trunk {trunk['dir']}/log.r2" in \
            str(failed.value)
    assert sorted(got) == [("a", 1), ("b", 1), ("trunk", 1)]


def test_a_stopped_trunk_has_finished_at_its_stop_line_and_phase_1_checkpoint(tmp_path):
    d = str(tmp_path)
    case = dict(dir=d, extra=["-var", "stop_after", "pre_shear"])
    (tmp_path / "r1.dat").write_text("# phase strain\n")
    (tmp_path / "log.r1").write_text("in.reversal: stop_after pre_shear: stopping after "
                                     "checkpoint 3 at the end of phase 1 (x.state)\n")
    assert not runner.case_finished(case, 1)            # no checkpoint
    (tmp_path / "ckpt.r1.state").write_text("variable ck_label string phase1_loop\n")
    assert not runner.case_finished(case, 1)            # not phase 1's end
    (tmp_path / "ckpt.r1.state").write_text("variable ck_gen equal 3\n"
                                            "variable ck_label string phase1_end\n")
    assert runner.case_finished(case, 1)
    # nor is it a finished run of the whole protocol, nor a whole run a stopped one
    assert not runner.case_finished(dict(case, extra=[]), 1)
    (tmp_path / "log.r1").write_text("reversal: done, output in r1.dat\n")
    assert runner.case_finished(dict(case, extra=[]), 1) and not runner.case_finished(case, 1)
