"""Invalid uses of compute lubcontact/stress and lubcontact/micro (their bad
arguments are rows of test_bad_input.py's table).

Debian's LAMMPS is built without LAMMPS_EXCEPTIONS (an error inside a Python
instance ends the interpreter), so each deck runs in a child process with
the launcher (conftest.run_deck) and the test reads its error text.
"""

import os
import subprocess

import pytest

from conftest import REPO, lammps_version, run_deck, subprocess_env

HEAD = """units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 single 5 5 5 units box
create_atoms 1 single 6.02 5 5 units box
set group all diameter 1.0 density 1.0
set atom 1 vx 0.1
"""
LUBCONTACT = """pair_style lubcontact estimate no
pair_coeff * * 0.1 0.001 0.05 20000.0 5714.285714 0.2 0.0
"""


def fails_with(tmp_path, deck, *texts):
    rc, out, log = run_deck(deck, tmp_path)
    assert rc != 0, f"deck did not fail:\n{out}"
    assert "ERROR" in out, out
    for text in texts:
        assert text in out, f"missing {text!r} in:\n{out}"
    return out


def test_a_valid_deck_runs(tmp_path):
    # the decks below differ from this one by the error only
    rc, out, log = run_deck(HEAD + LUBCONTACT + "compute S all lubcontact/stress kinetic yes\n"
                            "compute M all lubcontact/micro fc_min 0.5 pdf 0 0.05 5\n"
                            "thermo_style custom step c_S[1][1] c_M[3] c_M[1][2]\nrun 0\n",
                            tmp_path)
    assert rc == 0, out
    assert "ERROR" not in out


@pytest.mark.parametrize("style", ["lubcontact/stress", "lubcontact/micro"])
def test_requires_pair_lubcontact(tmp_path, style):
    deck = (HEAD + "pair_style gran/hooke 2000.0 NULL 50.0 NULL 0.5 0\npair_coeff * *\n"
            f"compute C all {style}\nrun 0\n")
    fails_with(tmp_path, deck, f"compute {style} requires pair_style lubcontact")


@pytest.mark.parametrize("style", ["lubcontact/stress", "lubcontact/micro"])
def test_pair_style_changed_after_the_compute(tmp_path, style):
    deck = (HEAD + LUBCONTACT + f"compute C all {style}\nrun 0\n"
            "pair_style gran/hooke 2000.0 NULL 50.0 NULL 0.5 0\npair_coeff * *\nrun 0\n")
    fails_with(tmp_path, deck, f"compute {style} requires pair_style lubcontact")


@pytest.mark.parametrize("style, ref", [("lubcontact/stress", "c_C[1][4]"),
                                        ("lubcontact/micro", "c_C[3]")])
def test_stale_force_pass_in_output(tmp_path, style, ref):
    # output at a step without a force pass of its own ('run 0 pre no'
    # after the step counter moved): the compute refuses the old pass
    deck = (HEAD + LUBCONTACT + f"compute C all {style}\nthermo_style custom step {ref}\n"
            "run 0\nreset_timestep 10\nrun 0 pre no\n")
    fails_with(tmp_path, deck, f"compute {style} reads the force pass of pair lubcontact",
               "last pass was at step 0 and this is step 10")


@pytest.mark.parametrize("style, ref", [("lubcontact/stress", "c_C[1][4]"),
                                        ("lubcontact/micro", "c_C[3]")])
def test_stale_value_in_a_variable_between_runs(tmp_path, style, ref):
    deck = (HEAD + LUBCONTACT + f"compute C all {style}\nrun 0\n"
            f"variable x equal {ref}\nprint \"x = ${{x}}\"\n")
    if lammps_version() <= 20210929:
        # between runs a variable only reads a value that is current: LAMMPS
        # stops before the compute is asked (reference it in thermo_style of
        # the last run to read it afterwards)
        fails_with(tmp_path, deck, "Compute used in variable between runs is not current")
    else:
        # later LAMMPS (4Feb2025) asks the compute, which reads the pass of
        # the run's last step: current, so the value is given
        rc, out, log = run_deck(deck, tmp_path)
        assert rc == 0 and "x = " in out, out


@pytest.mark.parametrize("style, ref", [("lubcontact/stress", "c_C[1][4]"),
                                        ("lubcontact/micro", "c_C[3]")])
def test_variable_after_run_reads_the_last_pass(tmp_path, style, ref):
    # the supported way: computed in the last step's thermo output
    deck = (HEAD + LUBCONTACT + f"compute C all {style}\nthermo_style custom step {ref}\n"
            f"run 0\nvariable x equal {ref}\nprint \"x = ${{x}}\"\n")
    rc, out, log = run_deck(deck, tmp_path)
    assert rc == 0 and "x = " in out, out


STALE_PYTHON = """
import sys
sys.path.insert(0, {tests!r})
import lubcontact
from lammps import LMP_STYLE_GLOBAL, {ctype}
lmp = lubcontact.lammps(cmdargs=["-nocite", "-log", "none", "-echo", "none"])
lmp.commands_string({deck!r})
print("VALUE", lmp.numpy.extract_compute("C", LMP_STYLE_GLOBAL, {ctype}))
"""


@pytest.mark.parametrize("style, ctype", [("lubcontact/stress", "LMP_TYPE_ARRAY"),
                                          ("lubcontact/micro", "LMP_TYPE_VECTOR")])
def test_stale_force_pass_from_python(tmp_path, style, ctype):
    # lammps.extract_compute() calls the compute itself when it is not
    # current: after the step counter moved there is no pass to read
    deck = HEAD + LUBCONTACT + f"compute C all {style}\nrun 0\nreset_timestep 10\n"
    script = STALE_PYTHON.format(
        tests=os.path.join(REPO, "tests", "python"), ctype=ctype, deck=deck)
    env = subprocess_env()
    env["PYTHONPATH"] = os.path.join(REPO, "python") + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.run(["/usr/bin/python3", "-c", script], cwd=str(tmp_path), env=env,
                          capture_output=True, text=True, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "VALUE" not in out, out
    assert f"compute {style} reads the force pass of pair lubcontact" in out, out


def _thermo_values(out, header):
    """First value row after each thermo header line starting with `header`."""
    lines = out.splitlines()
    return [float(lines[k + 1].split()[1]) for k, line in enumerate(lines)
            if line.split()[:2] == header.split()]


def test_compute_follows_a_recreated_pair_style(tmp_path):
    # the pair style is deleted and made anew while the compute lives: the
    # compute must observe the new one (no dangling observer), and a deleted
    # compute must leave the pair style alone
    deck = (HEAD + LUBCONTACT + "compute S all lubcontact/stress\ncompute M all lubcontact/micro\n"
            "thermo_style custom step c_S[1][1] c_M[3]\nrun 0\n"
            "uncompute M\n"
            "pair_style soft 1.0\npair_coeff * * 0.0\n" + LUBCONTACT +
            "thermo_style custom step c_S[1][1]\nrun 0\n"
            "set atom 1 vx 0.2\nrun 0\n"
            "thermo_style custom step pe\nuncompute S\nrun 0\nclear\nprint DONE\n")
    rc, out, log = run_deck(deck, tmp_path)
    assert rc == 0 and "ERROR" not in out and "DONE" in out, out
    values = _thermo_values(out, "Step c_S[1][1]")
    assert len(values) == 3 and values[0] != 0.0
    assert values[1] == pytest.approx(values[0], rel=1e-12)
    # the squeeze force is linear in the approach speed
    assert values[2] == pytest.approx(2.0 * values[0], rel=1e-6)
