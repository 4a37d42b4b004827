"""The driver's --resume through every engine: an ensemble stopped after a checkpoint
(checkpoint_quit, as a kill would, or a real SIGKILL) continues to the uninterrupted
run's tables, byte for byte; a checkpoint of another protocol or another N, or a
missing restart file, stops it with the deck's message and changes nothing."""

import json
import os
import re
import subprocess
import sys

import pytest

from conftest import REPO, same_resumed_table, subprocess_env
from test_engines import TINY, driver, outputs


def failing_driver(args):
    """The driver expected to stop with an error; returns its stderr."""
    env = dict(subprocess_env(), PYTHONPATH=os.path.join(REPO, "python"))
    done = subprocess.run([sys.executable, "-m", "lubcontact.reversal"] + args, env=env,
                          capture_output=True, text=True)
    assert done.returncode != 0, done.stdout[-2000:]
    return done.stderr


def hashes(folder):
    """{name: sha256} of the files in folder but the engine's launch files (the partition
    wrapper and the job script, written again for every launch)."""
    import hashlib
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in folder.iterdir()
            if p.is_file() and not p.name.startswith(("in.partition.", "job.sh"))}


# the pre-shear from step 30000 (after the packing) to 60000, the rest to 65000; with
# checkpoints every 10000 steps at 45000 (inside the pre-shear), 60000, 65000, then in
# the reversed shear; checkpoint_quit Q stops after the Q-th
RESUMED = TINY + ["--realisations", "2", "--jobs", "1", "--checkpoint-every", "10000"]


def engine_run(engine, out, more, d, fails=True):
    """The driver with engine (expected to fail unless fails is False; returns its stderr);
    the slurm engine's tasks run here, one after another."""
    args = ["--out", str(out), "--engine", engine] + RESUMED + more
    if engine != "slurm":
        return failing_driver(args) if fails else driver(args)
    driver(args)
    for seed in (1, 2):
        env = dict(subprocess_env(), SLURM_ARRAY_TASK_ID=str(seed), LAUNCH="env")
        subprocess.run(["bash", str(d / "job.sh")], env=env, capture_output=True)
    return ""


def aside(names, seed):
    """The name keep_log gives log.r<seed> when names are the folder's files."""
    k = 1
    while f"log.r{seed}.{k}" in names:
        k += 1
    return f"log.r{seed}.{k}"


@pytest.mark.parametrize("engine,quit", [("local", 2), ("partition", 1), ("slurm", 4)])
def test_a_killed_ensemble_resumes_to_the_uninterrupted_tables(tmp_path, engine, quit):
    driver(["--out", str(tmp_path / "full")] + RESUMED)
    full = outputs(tmp_path / "full/gdot_0.01", 2)
    out, d = tmp_path / "cut", tmp_path / "cut/gdot_0.01"
    # every realisation stops after its quit-th checkpoint, as a kill would
    said = engine_run(engine, out, ["--override", "checkpoint_quit", str(quit)], d)
    if engine != "slurm":
        assert f"checkpoint_quit {quit}: stopping after checkpoint {quit}" in said, said
        assert "--resume runs them again" in said
    cut_logs = {s: (d / f"log.r{s}").read_text() for s in (1, 2)}
    assert all("reversal: done" not in log and f"stopping after checkpoint {quit}" in log
               for log in cut_logs.values())
    # a checkpoint of another protocol, or of another N: the deck's error, nothing changed
    state = d / "ckpt.r1.state"
    for words, text in ((["--override", "post_strain", "0.4"],
                         f"{state} is a checkpoint of post_strain 0.3, this run has post_strain "
                         "0.4; nothing was changed"),
                        (["--override", "N", "100"],
                         f"{state} is a checkpoint of N 120, this run has N 100; nothing was "
                         "changed")):
        before = hashes(d)
        said = engine_run(engine, out, ["--resume"] + words, d)
        log = (d / "log.r1").read_text()
        assert f"in.reversal: resume yes: {text}" in log, words
        if engine != "slurm":
            assert f"in.reversal: resume yes: {text}" in said, said
        after = hashes(d)
        logs = {f"log.r{seed}": aside(before, seed) for seed in (1, 2)}
        assert {n: h for n, h in after.items() if n not in logs and n not in logs.values()} \
            == {n: h for n, h in before.items() if n not in logs}, words
        assert set(after) == set(before) | set(logs.values()), words
        assert all(after[new] == before[old] for old, new in logs.items()), words
    # a restart file the state file names, missing: a clear error
    restart = next(d.glob("ckpt.r2.g*.restart"))
    restart.rename(tmp_path / "aside")
    said = engine_run(engine, out, ["--resume"], d)
    message = f"names the restart file {restart}, which is missing"
    assert message in (d / "log.r2").read_text()
    if engine != "slurm":
        assert message in said, said
    (tmp_path / "aside").rename(restart)
    # resumed: the uninterrupted tables, byte for byte
    engine_run(engine, out, ["--resume"], d, fails=False)
    if engine == "slurm":
        driver(["--out", str(out), "--no-run"] + RESUMED)
    got = outputs(d, 2)
    for name in full:
        if name.startswith("words."):
            assert json.loads(full[name]) == json.loads(got[name]), name
        elif name.endswith(".dat") and name.startswith("r"):
            assert same_resumed_table(full[name], got[name]), name
        else:
            assert full[name] == got[name], name
    for seed in (1, 2):
        assert "reversal: done" in (d / f"log.r{seed}").read_text()
        assert (d / f"log.r{seed}.1").read_text() == cut_logs[seed]
    assert (out / "report.md").exists()


def test_an_ensemble_killed_with_sigkill_resumes_to_the_uninterrupted_table(tmp_path):
    import signal
    import time
    one = TINY + ["--realisations", "1", "--jobs", "1", "--checkpoint-every", "10000"]
    driver(["--out", str(tmp_path / "full")] + one)
    full = outputs(tmp_path / "full/gdot_0.01", 1)
    d = tmp_path / "cut/gdot_0.01"
    env = dict(subprocess_env(), PYTHONPATH=os.path.join(REPO, "python"))
    proc = subprocess.Popen([sys.executable, "-m", "lubcontact.reversal", "--out",
                             str(tmp_path / "cut")] + one, env=env, start_new_session=True,
                            stdout=subprocess.DEVNULL)
    # the driver and its LAMMPS killed at once, in the reversed shear, once its first
    # checkpoint there (the 4th) is in place and before the end
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None:
        state = d / "ckpt.r1.state"
        if state.exists() and "ck_gen equal 4" in state.read_text():
            break
        time.sleep(0.01)
    alive = proc.poll() is None
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert alive, "the ensemble ended before it could be killed"
    killed = (d / "log.r1").read_text()
    assert "reversal: done" not in killed
    gen = re.search(r"variable ck_gen equal (\d+)", (d / "ckpt.r1.state").read_text()).group(1)
    driver(["--out", str(tmp_path / "cut"), "--resume"] + one)
    got = outputs(d, 1)
    assert set(got) == set(full)
    assert all(same_resumed_table(full[n], got[n]) if n.startswith("r") and n.endswith(".dat")
               else full[n] == got[n] for n in full)
    assert (d / "log.r1.1").read_text() == killed
    assert f"continuing from checkpoint {gen} " in (d / "log.r1").read_text() and int(gen) >= 4
