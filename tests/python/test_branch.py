"""Trunks and branches of in.reversal (stop_after, branch_from; the branch
contract of issue 28's restart protocol): a trunk stopped after the
pre-shear and a branch from its checkpoint write the uninterrupted run's
table and PDF snapshots bitwise, with the checkpoints at the same steps; a
branch leaves every file of the trunk as it was; bad words stop the deck
naming them and write nothing; a trunk's log is no finished realisation."""

import glob
import hashlib
import os
import re

import pytest

from test_checkpoint import DECK, checkpoints, deck
from conftest import same_resumed_table
from lubcontact.reversal import runner

# the variables a branch may change (checkpoint_resume.lmp's skipped block)
AFTER_PHASE1 = {"rest_strain", "post_strain", "per_decade", "ramp_strain", "ramp_floor",
                "post_rate", "ramp", "rest_until_still", "still_tol", "flow_change",
                "spin_reset"}
STOP = ("-var", "stop_after", "pre_shear")
# the driver's three protocols, and every variable of the skipped block changed at once
# (the rest until still, longer rest and reversed shear, the ramp at half the rate)
PROTOCOLS = {
    "profile": (),
    "rate": ("-var", "flow_change", "rate"),
    "rate_spin": ("-var", "flow_change", "rate", "-var", "spin_reset", "yes"),
    "every after-phase-1 variable": (
        "-var", "rest_strain", "0.02", "-var", "post_strain", "0.2", "-var", "per_decade", "4",
        "-var", "ramp", "yes", "-var", "ramp_strain", "0.02", "-var", "ramp_floor", "0.01",
        "-var", "post_rate", "0.5", "-var", "rest_until_still", "yes",
        "-var", "still_tol", "0.0005", "-var", "flow_change", "rate",
        "-var", "spin_reset", "yes"),
}


def digests(pattern):
    """{path: sha256} of the files matching pattern."""
    return {p: hashlib.sha256(open(p, "rb").read()).hexdigest() for p in glob.glob(pattern)}


def trunk(tmp_path, *words):
    """A trunk tmp_path/trunk.dat, log.trunk, checkpoint tmp_path/ck_trunk; returns
    (log text, prefix)."""
    _, log, _ = deck(tmp_path, "trunk", *words, *STOP)
    return log, str(tmp_path / "ck_trunk")


def pdfs(tmp_path, name):
    """{moment: text} of the PDF(h) snapshots of run name."""
    return {m: open(tmp_path / f"pdf_{name}_{m}.dat").read()
            for m in ("steady", "rest", "reversed")}


def test_the_skipped_block_is_the_contract_list_and_acts_after_phase_1():
    """checkpoint_resume.lmp: the comparisons one jump skips are those of
    AFTER_PHASE1, and each of them is compared there once."""
    text = open(os.path.join(DECK, "checkpoint_resume.lmp")).read()
    skipped = re.search(r'if "\$\{branch_on\} == 1" then "jump SELF ck_after_phase1"\n(.*?)\n'
                        r"label\s+ck_after_phase1\n", text, re.S)
    assert skipped, "no block that a branch jumps around"
    names = re.findall(r'^if "\$\{ck_id_(\w+)\} != ', skipped.group(1), re.M)
    assert set(names) == AFTER_PHASE1 and len(names) == len(AFTER_PHASE1)
    everywhere = re.findall(r'^if "\$\{ck_id_(\w+)\} != ', text, re.M)
    assert len(everywhere) == len(set(everywhere))


@pytest.mark.parametrize("protocol", list(PROTOCOLS))
def test_a_trunk_and_a_branch_write_the_uninterrupted_table_bitwise(tmp_path, protocol):
    words = PROTOCOLS[protocol]
    log, prefix = trunk(tmp_path)
    assert "in.reversal: stop_after pre_shear: stopping after checkpoint " in log
    full, full_log, _ = deck(tmp_path, "full", *words)
    branch, branch_log, _ = deck(tmp_path, "branch", *words, "-var", "branch_from", prefix)
    g = checkpoints(log)[-1][0]
    assert f"continuing from checkpoint {g} ({prefix}.state) at step " in branch_log
    assert "reversal: done" in branch_log
    # the checkpoints: the trunk's those of phase 1, the branch's the rest, at the same
    # steps and labels as the uninterrupted run's
    assert checkpoints(log)[-1][2] == "phase1_end"
    assert checkpoints(log) + checkpoints(branch_log) == checkpoints(full_log)
    assert same_resumed_table(full.read_text(), branch.read_text())
    assert pdfs(tmp_path, "full") == pdfs(tmp_path, "branch")
    if protocol == "every after-phase-1 variable":
        assert "# rest_until_still: still after" in full.read_text()


def test_a_branch_changes_no_file_of_its_trunk_and_resumes_from_its_own(tmp_path):
    _, prefix = trunk(tmp_path)
    before = digests(prefix + "*")
    assert sorted(os.path.basename(p) for p in before) == \
        ["ck_trunk.g3.dat", "ck_trunk.g3.restart", "ck_trunk.state"]
    words = PROTOCOLS["rate_spin"]
    full, _, _ = deck(tmp_path, "full", *words)
    # a branch stopped after its own first checkpoint (as a kill would) goes on from
    # that one with resume yes, to the same table; the trunk stays as it was throughout
    _, stopped, _ = deck(tmp_path, "branch", *words, "-var", "branch_from", prefix,
                         "-var", "checkpoint_quit", "1")
    assert "stopping after checkpoint 4" in stopped and "reversal: done" not in stopped
    assert digests(prefix + "*") == before
    out, resumed, _ = deck(tmp_path, "branch", *words, "-var", "resume", "yes")
    assert f"continuing from checkpoint 4 ({tmp_path}/ck_branch.state)" in resumed
    assert same_resumed_table(full.read_text(), out.read_text())
    assert digests(prefix + "*") == before
    # a second branch from it, another protocol: the same
    deck(tmp_path, "other", "-var", "branch_from", prefix)
    assert digests(prefix + "*") == before


def test_a_trunk_is_no_finished_realisation_and_resumes_to_the_same_checkpoint(tmp_path):
    """runner.finished() reads the log: a trunk's lacks the end line.  A trunk killed
    within the pre-shear goes on with resume yes to the same checkpoint, and one
    resumed at its end stops at once."""
    _, log, rc = deck(tmp_path, "r1", *STOP)
    assert rc == 0 and "reversal: done" not in log
    assert not runner.finished(str(tmp_path), 1)
    whole = digests(str(tmp_path / "ck_r1") + "*")
    deck(tmp_path, "r2", *STOP, "-var", "checkpoint_quit", "1")
    _, again, _ = deck(tmp_path, "r2", *STOP, "-var", "resume", "yes")
    assert "stopping after checkpoint 3 at the end of phase 1" in again
    # the same files, the state file but for its own names of them
    assert {os.path.basename(p).replace("r2", "r1"): h for p, h in
            digests(str(tmp_path / "ck_r2") + "*").items() if not p.endswith(".state")} == \
        {os.path.basename(p): h for p, h in whole.items() if not p.endswith(".state")}
    assert len(whole) == 3 and (tmp_path / "r1.dat").read_text() == \
        (tmp_path / "r2.dat").read_text()
    _, at_once, rc = deck(tmp_path, "r2", *STOP, "-var", "resume", "yes")
    assert rc == 0 and "continuing from checkpoint 3 " in at_once
    assert f"stopping after checkpoint 3 at the end of phase 1 ({tmp_path}/ck_r2.state)" \
        in at_once
    assert not runner.finished(str(tmp_path), 2)
    # a branch is one
    deck(tmp_path, "r3", "-var", "branch_from", str(tmp_path / "ck_r1"))
    assert runner.finished(str(tmp_path), 3)


def test_bad_trunk_and_branch_words_stop_the_deck_and_write_nothing(tmp_path):
    _, prefix = trunk(tmp_path)
    deck(tmp_path, "early", "-var", "checkpoint_quit", "1")
    early = str(tmp_path / "ck_early")
    before = digests(str(tmp_path / "ck_*"))
    state = f"{prefix}.state"
    branch = ("-var", "branch_from", prefix)
    own = str(tmp_path / "ck_bad")
    cases = [
        ((*STOP,), "none", "stop_after pre_shear needs a checkpoint (-var checkpoint PREFIX, "
         "the PREFIX.state a branch starts from), not checkpoint none"),
        (("-var", "stop_after", "rest"), own, "stop_after is rest; expected none or pre_shear"),
        (("-var", "branch_from", early), own,
         f"branch_from {early}: {early}.state is a checkpoint at phase1_loop (step 31000); "
         "expected phase1_end, the end of the pre-shear (a run stopped with stop_after "
         "pre_shear)"),
        ((*branch, "-var", "N", "120"), own,
         f"branch_from {prefix}: {state} is a checkpoint of N 100, this run has N 120; "
         "nothing was changed"),
        ((*branch, "-var", "pair_options", "series paper"), own,
         f"branch_from {prefix}: {state} is a checkpoint of pair_options '', this run has "
         "pair_options 'series paper'; nothing was changed"),
        ((*branch, "-var", "ramp_stiffness", "yes"), own,
         f"branch_from {prefix}: {state} is a checkpoint of ramp_stiffness no, this run has "
         "ramp_stiffness yes; nothing was changed"),
        ((*branch, "-var", "resume", "yes"), own,
         f"branch_from {prefix} and resume yes together: a branch starts once from "
         "branch_from; a killed branch goes on from its own checkpoint (-var checkpoint "
         "PREFIX) with resume yes and no branch_from"),
        (branch, "none", f"branch_from {prefix} needs a checkpoint prefix of the branch "
         "(-var checkpoint PREFIX, under which it writes its checkpoints), not checkpoint none"),
        ((*branch, *STOP), own, f"branch_from {prefix} and stop_after pre_shear together: a "
         "branch starts after the pre-shear; use stop_after none"),
        (branch, prefix, f"branch_from {prefix}: checkpoint {prefix} holds checkpoint 3 of its "
         f"own ({prefix}.g3.*), which the branch would remove: the branch needs a checkpoint "
         "prefix other than branch_from"),
        (("-var", "branch_from", own + "_x"), own, f"branch_from {own}_x: no checkpoint "
         f"{own}_x.state (branch_from {own}_x): nothing to branch from"),
    ]
    for words, ck, text in cases:
        _, log, rc = deck(tmp_path, "bad", *words, check=False, prefix=ck)
        assert rc != 0 and f"in.reversal: {text}" in log, words
        assert digests(str(tmp_path / "ck_*")) == before, words
        assert not (tmp_path / "bad.dat").exists(), words
