"""Checkpoints of in.reversal (checkpoint.lmp, checkpoint_resume.lmp,
checkpoint_restore.lmp): a run stopped after a checkpoint and continued with
resume yes writes the uninterrupted run's table, bitwise; a checkpoint of
another run, or a missing one, stops the deck with a message naming the
variable (or the file) and changes nothing."""

import glob
import os
import re
import signal
import subprocess
import time

import pytest

from conftest import EXAMPLES, same_resumed_table, subprocess_env
from lubcontact import reversal

DECK = os.path.join(EXAMPLES, "reversal")
# 100 spheres, gdot dt 1e-5: 1000 steps per output interval of phase 1,
# 333 of the rest, 10000 to strain 0.1 after reversal, 666 per interval after
SHORT = ["-var", "N", "100", "-var", "pre_strain", "0.03", "-var", "rest_strain", "0.01",
         "-var", "post_strain", "0.12", "-var", "npoints", "3", "-var", "per_decade", "3",
         "-var", "gdot", "0.01", "-var", "checkpoint_every", "1000"]
# in.reversal's index variables that do not change what is simulated (where
# the output goes, the checkpoints themselves) or that only control stress
# reads, which cannot be checkpointed; every other one is in the identity
NOT_IDENTITY = {"out", "pdf_prefix", "images", "image_prefix", "out_packing", "checkpoint",
                "checkpoint_every", "resume", "checkpoint_quit", "stress_target",
                "stress_tau", "stress_pre_strain", "q", "dq", "stop_after", "branch_from"}


def deck(tmp_path, name, *words, check=True, prefix=None):
    """in.reversal with SHORT (words first: the first -var of a name wins), its
    table tmp_path/<name>.dat and checkpoints <prefix> (default tmp_path/ck_<name>);
    returns (table, log text, returncode)."""
    out, log = tmp_path / f"{name}.dat", tmp_path / f"log.{name}"
    prefix = prefix or str(tmp_path / f"ck_{name}")
    args = [reversal.launcher(), "-in", "in.reversal", "-log", str(log), "-screen", "none",
            "-nocite"] + list(words) + SHORT + [
            "-var", "out", str(out), "-var", "pdf_prefix", str(tmp_path / f"pdf_{name}"),
            "-var", "checkpoint", prefix]
    done = subprocess.run(args, cwd=DECK, env=subprocess_env(), check=check)
    return out, log.read_text() if log.exists() else "", done.returncode


def checkpoints(log):
    """[(generation, step, label)] of the checkpoints a log reports."""
    return [(int(g), int(s), label) for g, s, label in re.findall(
        r"^in.reversal: checkpoint (\d+) at step (\d+) \(\S+; continues at (\w+)", log, re.M)]


def test_the_checkpoints_are_at_the_run_breaks_and_phase_ends(tmp_path):
    _, log, _ = deck(tmp_path, "full")
    found = checkpoints(log)
    # every 1000 steps within phase 1 (3 intervals), at the ends of phases 1
    # and 2, then in the log-spaced window and after it
    labels = [label for _, _, label in found]
    assert labels[:4] == ["phase1_loop", "phase1_loop", "phase1_end", "phase2_end"], labels
    assert [g for g, _, _ in found] == list(range(1, len(found) + 1))
    steps = [s for _, s, _ in found]
    assert all(b - a >= 1000 for a, b, label in zip(steps, steps[1:], labels[1:])
               if not label.endswith("_end"))
    # one generation is kept: its restart file, its table copy and the state file
    assert sorted(os.path.basename(p) for p in glob.glob(str(tmp_path / "ck_full*"))) == \
        [f"ck_full.g{len(found)}.dat", f"ck_full.g{len(found)}.restart", "ck_full.state"]
    assert "reversal: done" in log


# the cheaper protocol's options but the rest until still: a fast pre-shear,
# only fix deform's rate changed at cessation and reversal, the spins reset
CHEAP = ("-var", "fast_pre_strain", "0.01", "-var", "fast_pre_rate", "3",
         "-var", "flow_change", "rate", "-var", "spin_reset", "yes")


@pytest.mark.parametrize("ramp, options", [("no", ()), ("yes", ()), ("no", CHEAP)],
                         ids=["ramp no", "ramp yes", "cheaper protocol"])
def test_a_resumed_run_writes_the_uninterrupted_table_bitwise(tmp_path, ramp, options):
    words = ("-var", "ramp", ramp) + options
    full, log, _ = deck(tmp_path, "full", *words)
    every = checkpoints(log)
    reference = full.read_text()
    if options:
        assert "fast pre-shear to strain" in log
    # stop after each checkpoint in turn (checkpoint_quit) and resume
    for n, (_, _, label) in enumerate(every, start=1):
        out, stopped, rc = deck(tmp_path, "part", *words, "-var", "checkpoint_quit", str(n))
        assert rc == 0 and "reversal: done" not in stopped
        assert f"stopping after checkpoint {n}" in stopped
        out, resumed, _ = deck(tmp_path, "part", *words, "-var", "resume", "yes")
        assert f"continuing from checkpoint {n} " in resumed and f"at {label}," in resumed
        assert "reversal: done" in resumed
        assert same_resumed_table(reference, out.read_text()), (n, label)
    if ramp == "yes":   # the ramp's rate changes are resumed within the log-spaced window
        assert "phase3log" in [label for _, _, label in every]


def test_a_run_killed_after_a_checkpoint_resumes_to_the_same_table(tmp_path):
    full, _, _ = deck(tmp_path, "full")
    prefix = str(tmp_path / "ck_kill")
    args = [reversal.launcher(), "-in", "in.reversal", "-log", str(tmp_path / "log.kill"),
            "-screen", "none", "-nocite"] + SHORT + [
            "-var", "out", str(tmp_path / "kill.dat"), "-var", "pdf_prefix",
            str(tmp_path / "pdf_kill"), "-var", "checkpoint", prefix]
    proc = subprocess.Popen(args, cwd=DECK, env=subprocess_env())
    # kill it once the end of phase 1's checkpoint (generation 3) is in place
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if os.path.exists(prefix + ".state") and \
                "ck_gen equal 3" in open(prefix + ".state").read():
            break
        time.sleep(0.02)
    killed = proc.poll() is None
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert killed, "the run ended before it could be killed"
    out, resumed, _ = deck(tmp_path, "kill", "-var", "resume", "yes")
    assert "continuing from checkpoint" in resumed and "reversal: done" in resumed
    assert same_resumed_table(full.read_text(), out.read_text())


def test_a_checkpoint_of_another_run_is_refused_and_nothing_changes(tmp_path):
    out, _, _ = deck(tmp_path, "run", "-var", "checkpoint_quit", "3")
    files = {p: open(p, "rb").read() for p in glob.glob(str(tmp_path / "ck_run*")) + [str(out)]}
    state = str(tmp_path / "ck_run.state")
    cases = [(("-var", "N", "120"), f"{state} is a checkpoint of N 100, this run has N 120"),
             (("-var", "pre_strain", "0.6"),
              f"{state} is a checkpoint of pre_strain 0.03, this run has pre_strain 0.6"),
             (("-var", "set", "mu_0.5"),
              f"{state} is a checkpoint of set 'base', this run has set 'mu_0.5'"),
             (("-var", "pair_options", "series paper"),
              f"{state} is a checkpoint of pair_options '', this run has pair_options "
              "'series paper'")]
    for words, text in cases:
        _, log, rc = deck(tmp_path, "run", *words, "-var", "resume", "yes", check=False)
        assert rc != 0 and f"in.reversal: resume yes: {text}; nothing was changed" in log, words
        assert {p: open(p, "rb").read() for p in files} == files, words
        assert sorted(glob.glob(str(tmp_path / "ck_run*"))) == sorted(p for p in files
                                                                      if p != str(out))


def test_resume_without_a_checkpoint_is_refused(tmp_path):
    missing = str(tmp_path / "nowhere")
    _, log, rc = deck(tmp_path, "none", "-var", "resume", "yes", check=False, prefix=missing)
    assert rc != 0
    assert (f"in.reversal: resume yes: no checkpoint {missing}.state (checkpoint {missing}): "
            "nothing to continue from") in log
    assert not (tmp_path / "none.dat").exists()
    _, log, rc = deck(tmp_path, "none", "-var", "resume", "yes", check=False, prefix="none")
    assert rc != 0
    assert ("in.reversal: resume yes needs the prefix of a checkpoint (-var checkpoint PREFIX, "
            "whose PREFIX.state is read), not checkpoint none") in log
    for words, text in ((("-var", "resume", "maybe"), "resume is maybe; expected yes or no"),
                        (("-var", "checkpoint_every", "0"),
                         "checkpoint_every must be a number of steps >= 1, not 0"),
                        (("-var", "control", "stress"), "control stress cannot be checkpointed"),
                        (("-var", "model", "stock"), "model stock cannot be checkpointed")):
        _, log, rc = deck(tmp_path, "bad", *words, check=False)
        assert rc != 0 and f"in.reversal: {text}" in log.replace(
            f"checkpoint {tmp_path}/ck_bad: ", ""), words


def test_every_variable_that_changes_the_run_is_in_the_identity():
    text = {name: open(os.path.join(DECK, name)).read()
            for name in ("in.reversal", "checkpoint.lmp", "checkpoint_resume.lmp")}
    variables = set(re.findall(r"^variable\s+(\w+)\s+index\b", text["in.reversal"], re.M))
    written = set(re.findall(r"^variable ck_id_(\w+) string", text["checkpoint.lmp"], re.M))
    compared = set(re.findall(r"\$\{ck_id_(\w+)\}", text["checkpoint_resume.lmp"]))
    assert written == compared
    assert written == variables - NOT_IDENTITY


def test_a_run_continued_from_a_restart_file_sums_in_the_order_of_one_continued_in_memory(
        tmp_path):
    """pair lubcontact orders each run's first neighbour list (init_style), as the
    first run after read_restart does: a run that starts two steps after the list
    of the run before was built sums its pairs in the same order, to the last bit,
    as a run started from a restart file written there.  The file's positions are
    read as they are (conftest.read_restart: noremap on LAMMPS from 23Jun2022 on,
    whose default remap moves some by one bit, as checkpoint_resume.lmp does)."""
    from conftest import pack_suspension, read_restart, run_deck, shear_commands
    data = str(tmp_path / "packing.data")
    L = pack_suspension(data, N=150, phi=0.5)
    thermo = ["thermo_modify format float %.17g", "thermo 10"]
    # the restart file keeps the positions in memory (checkpoint.lmp: with fix
    # deform's remap v a second write_restart takes them through its round trip)
    first = shear_commands(data, L) + thermo + [
        "run 100 post no", "run 2 post no", f"write_restart {tmp_path}/at102.restart",
        "write_restart /dev/null", "run 2 post no", "run 100 post no"]
    again = [read_restart(f"{tmp_path}/at102.restart")] + shear_commands(data, L, read=False) \
        + thermo + ["run 2 post no", "run 100 post no"]
    lines = []
    for commands in (first, again):
        rc, screen, log = run_deck(commands, tmp_path, timeout=120)
        assert rc == 0, screen[-2000:]
        lines.append({int(w[0]): w[1:] for w in (line.split() for line in log.splitlines())
                      if len(w) == 8 and w[0].isdigit() and int(w[0]) > 102})
    assert sorted(lines[0]) == sorted(lines[1]) and len(lines[0]) >= 10
    assert lines[0] == lines[1]


def test_a_run_resumed_after_a_rest_until_still_differs_only_in_round_off(tmp_path):
    """rest_until_still yes takes no checkpoint within the rest; resumed at the
    rest's end or after, the table is the uninterrupted one's but for the
    pressures of the tangential forces, zero but for round-off (r . F_t = 0),
    whose round-off differs: some tallies are summed in another order."""
    words = ("-var", "rest_until_still", "yes", "-var", "still_tol", "0.0005")
    full, log, _ = deck(tmp_path, "full", *words)
    assert "in.reversal: the rest was still after" in log
    labels = [label for _, _, label in checkpoints(log)]
    assert "phase2_loop" not in labels
    n = labels.index("phase2_end") + 1
    deck(tmp_path, "part", *words, "-var", "checkpoint_quit", str(n))
    out, resumed, _ = deck(tmp_path, "part", *words, "-var", "resume", "yes")
    assert f"continuing from checkpoint {n} " in resumed
    ref, got = (p.read_text().splitlines() for p in (full, out))
    assert len(ref) == len(got)
    names = ref[0].split()[1:]
    round_off = {names.index("P_lt"), names.index("P_ct")}
    pressure = names.index("P")
    for a, b in zip(ref, got):
        if a.startswith("#"):
            assert a == b
            continue
        x, y = a.split(), b.split()
        for j, (u, v) in enumerate(zip(x, y)):
            if j in round_off:
                assert abs(float(u) - float(v)) <= 1e-12 * abs(float(x[pressure])), (names[j], a)
            else:
                assert u == v, (names[j], a, b)
