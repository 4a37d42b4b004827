"""The force pass records pairs for the lubcontact computes only on the steps
LAMMPS says they will be invoked (thermo, fix ave/time, ...), at run set-up
and on a run's last step. Values must be the same as when every pass is
recorded: compared here against runs that output the compute every step."""

import re

import pytest

from conftest import new_lammps, run_deck

# two spheres closing, one sliding past: lubrication, contact and history change every step
DECK = """units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 single 5 5 5 units box
create_atoms 1 single 6.01 5.3 5 units box
create_atoms 1 single 4.0 5.0 5.02 units box
set group all diameter 1.0 density 1.0
set atom 1 vx 0.4 vy 0.3
set atom 3 vx -0.2
pair_style lubcontact estimate no
pair_coeff * * 0.1 0.001 0.05 20000.0 5714.285714 0.2 0.0
timestep 0.001
fix move all nve/sphere
compute S all lubcontact/stress
compute M all lubcontact/micro
"""
FORMAT = "thermo_modify format float %.15g\n"    # after thermo_style, which resets it
WATCH = "c_S[1][4] c_S[2][1] c_S[7][4] c_M[1] c_M[16]"


def thermo_rows(log, ncols):
    """step -> values; a step printed twice (end of one run, set-up of the next)
    keeps its first line, the end of the run."""
    rows = {}
    for line in log.splitlines():
        words = line.split()
        if len(words) == ncols + 1 and re.fullmatch(r"\d+", words[0]):
            try:
                rows.setdefault(int(words[0]), [float(w) for w in words[1:]])
            except ValueError:
                pass
    return rows


@pytest.fixture(scope="module")
def every_step(tmp_path_factory):
    """The watched values at every step 0..12 (every pass recorded)."""
    rc, out, log = run_deck(DECK + f"thermo_style custom step {WATCH}\n" + FORMAT + "thermo 1\nrun 12\n",
                            tmp_path_factory.mktemp("every"))
    assert rc == 0, out
    rows = thermo_rows(log, 5)
    assert sorted(rows) == list(range(13))
    assert len({tuple(r) for r in rows.values()}) > 6    # the values really change
    return rows


def test_sparse_thermo_matches_every_step(tmp_path, every_step):
    rc, out, log = run_deck(DECK + f"thermo_style custom step {WATCH}\n" + FORMAT + "thermo 5\nrun 12\n",
                            tmp_path)
    assert rc == 0, out
    rows = thermo_rows(log, 5)
    assert sorted(rows) == [0, 5, 10, 12]
    for step, values in rows.items():
        assert values == pytest.approx(every_step[step], rel=1e-13, abs=1e-300), step


def test_fix_ave_time_averages_the_scheduled_steps(tmp_path, every_step):
    # an array element goes through a variable: fix ave/time then schedules every
    # compute (addstep_compute_all), since it cannot know which one the variable reads
    deck = DECK + ("variable sxy equal c_S[1][4]\n"
                   "fix A all ave/time 2 3 6 v_sxy c_M[1] file ave.txt format ' %.15g'\n"
                   "thermo 0\nrun 12\n")
    rc, out, log = run_deck(deck, tmp_path)
    assert rc == 0, out
    rows = {}
    with open(tmp_path / "ave.txt") as f:
        for line in f:
            if not line.startswith("#"):
                step, *values = line.split()
                rows[int(step)] = [float(v) for v in values]
    assert sorted(rows) == [6, 12]
    for step, values in rows.items():
        samples = [every_step[s] for s in (step - 4, step - 2, step)]
        want = [sum(s[k] for s in samples) / 3 for k in (0, 3)]
        assert values == pytest.approx(want, rel=1e-13), step


def test_read_from_python_after_each_run(tmp_path):
    # nothing outputs the compute: the last step of each run is recorded anyway.
    # Reference: the same three runs with the compute in thermo every step (split
    # runs differ from one run of 12: set-up recomputes the velocity-dependent forces)
    rc, out, log = run_deck(DECK + f"thermo_style custom step {WATCH}\n" + FORMAT + "thermo 1\n"
                            + "run 4\n" * 3, tmp_path)
    assert rc == 0, out
    reference = thermo_rows(log, 5)
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY
    lmp = new_lammps()
    lmp.commands_string(DECK + "thermo 0\n")
    got = []
    for _ in range(3):
        lmp.command("run 4")
        got.append(float(lmp.numpy.extract_compute("S", LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY)[0][3]))
    lmp.close()
    assert got == pytest.approx([reference[s][0] for s in (4, 8, 12)], rel=1e-13)
