"""The cheaper protocol's deck options of in.reversal (fast_pre_strain and
fast_pre_rate, rest_until_still and still_tol) and issue 28's restart options
(flow_change, spin_reset), on 100 spheres; the step count of
protocol.phase_steps() against the deck's own; and their bad input."""

import os
import re
import shutil
import subprocess

import numpy as np
import pytest

from conftest import EXAMPLES, REPO, subprocess_env
from lubcontact import analysis
from lubcontact import reversal
from lubcontact.reversal import runner

GDOT = 0.01
# 100 spheres, gdot dt 1e-5: the fast part 1000 steps, the pre-shear's points 1000
# steps apart, the rest 5 x 1000 steps (0.05/gdot), 10000 steps to strain 0.1
TINY = dict(reversal.SCALES["quick"], N=100, rates=(GDOT,), dt=0.001, npoints=5, per_decade=3,
            pre_strain=0.08, rest_strain=0.05, post_strain=0.12, ramp=False,
            fast_pre_strain=0.03, fast_pre_rate=3.0)


def packing_steps():
    """The steps of in.packing's own runs, which precede the protocol's."""
    with open(os.path.join(EXAMPLES, "packing", "in.packing")) as f:
        return sum(int(n) for n in re.findall(r"^run\s+(\d+)", f.read(), re.M))


def protocol_runs(log):
    """The steps of each run in a log after those of the packing."""
    runs, done = [int(n) for n in re.findall(r"for (\d+) steps with", log)], 0
    while done < packing_steps():
        done += runs.pop(0)
    assert done == packing_steps()
    return runs


def run_steps(log):
    """Every run's steps in a log, less those of the packing."""
    return sum(protocol_runs(log))


def run_reversal(tmp_path, name, settings=TINY, words=(), deck=None, check=True):
    """in.reversal with the driver's words for settings; returns (table or None, log text,
    return code). deck: the folder of a modified copy of the decks."""
    out, log = tmp_path / f"{name}.dat", tmp_path / f"log.{name}"
    args = [reversal.launcher(), "-in", "in.reversal", "-log", str(log), "-screen", "none",
            "-var", "out", str(out), "-var", "pdf_prefix", str(tmp_path / f"pdf_{name}")]
    args += list(words) + runner.deck_words(settings, settings["rates"][0], 1)
    done = subprocess.run(args, cwd=deck or os.path.join(EXAMPLES, "reversal"),
                          env=subprocess_env(), check=check)
    table = analysis.read_table(str(out)) if done.returncode == 0 else None
    return table, log.read_text(), done.returncode


def test_fast_pre_shear_writes_its_points_after_the_fast_part(tmp_path):
    table, log, _ = run_reversal(tmp_path, "fast")
    pre = table["phase"] == 1
    # the points of the pre-shear at gdot only, their strain counted from its start
    np.testing.assert_allclose(table["strain"][pre], [0.04, 0.05, 0.06, 0.07, 0.08], rtol=1e-9)
    assert np.all(table["rate"][pre] == 1.0)
    assert "in.reversal: fast pre-shear to strain 0.03 at 3.0 gdot, then gdot" in log
    # the fast part is one run of 0.03/(3 gdot dt) steps, the first after the packing's
    assert protocol_runs(log)[0] == 1000
    # the deck runs the steps phase_steps() counts
    phases = reversal.phase_steps(TINY, GDOT)
    assert phases == dict(fast=1000, pre=5000, rest=5000, post=12000)
    assert run_steps(log) == reversal.protocol_steps(TINY, GDOT)
    # without the fast part: the whole pre-shear at gdot, as before
    plain = dict(TINY, fast_pre_strain=0.0)
    table, log, _ = run_reversal(tmp_path, "plain", plain)
    np.testing.assert_allclose(table["strain"][table["phase"] == 1],
                               [0.016, 0.032, 0.048, 0.064, 0.08], rtol=1e-9)
    assert "in.reversal: fast pre-shear to" not in log.replace("print \"in.reversal: fast", "")
    assert "fast_pre_strain" not in runner.deck_words(plain, GDOT, 1)
    assert runner.deck_words(TINY, GDOT, 1)[-4:] == ["-var", "fast_pre_strain", "0.03",
                                                     "-var", "fast_pre_rate", "3.0"][-4:]
    assert run_steps(log) == reversal.protocol_steps(plain, GDOT)
    assert reversal.phase_steps(plain, GDOT)["fast"] == 0


def test_rest_until_still_keeps_the_rows_and_counts_its_steps(tmp_path):
    still = dict(TINY, rest_strain=0.5, rest_until_still=True)
    full = dict(still, rest_until_still=False)
    a, log_a, _ = run_reversal(tmp_path, "full", full)
    b, log_b, _ = run_reversal(tmp_path, "still", still)
    # the same rows, the same pre-shear, bit for bit
    np.testing.assert_array_equal(a["phase"], b["phase"])
    np.testing.assert_array_equal(a["strain"], b["strain"])
    pre = a["phase"] == 1
    for name in a:
        np.testing.assert_array_equal(a[name][pre], b[name][pre])
    found = re.search(r"in.reversal: the rest was still after (\d+) steps of 50000 ", log_b)
    assert found, log_b[-2000:]
    steps = int(found.group(1))
    assert 0 < steps < 10000 and steps % 100 == 0     # within the first of its 5 intervals
    # the rest's rows from the stop on repeat the still state
    rest = np.flatnonzero(b["phase"] == 2)
    for name in b:
        if name != "strain":
            assert np.all(b[name][rest] == b[name][rest[0]]), name
    assert "# rest_until_still: still after" in (tmp_path / "still.dat").read_text()
    # after reversal the transient is that of the full rest, to well within the noise
    rev = a["phase"] == 3
    early = rev & (a["strain"] <= 1e-3)
    s_bar = analysis.steady_mean(a, "s")
    assert np.max(np.abs(a["s"][early] - b["s"][early])) < 1e-3 * s_bar
    # the deck runs the steps phase_steps() counts with the rest's measured length
    measured = dict(still, rest_still_time=steps * still["dt"])
    assert reversal.phase_steps(measured, GDOT)["rest"] == steps
    assert run_steps(log_b) == reversal.protocol_steps(measured, GDOT)
    assert run_steps(log_a) == reversal.protocol_steps(full, GDOT)
    with pytest.raises(ValueError, match="rest_still_time"):
        reversal.phase_steps(dict(still, rest_still_time=None), GDOT)


def test_rest_until_still_waits_while_the_repulsion_moves_the_spheres(tmp_path):
    still = dict(TINY, rest_strain=0.5, rest_until_still=True)
    _, log, _ = run_reversal(tmp_path, "rep", still, words=("-var", "set", "rep_1e-6"))
    found = re.search(r"the rest was still after (\d+) steps of 50000 ", log)
    # the repulsion pushes the spheres apart through the whole rest: no early end, or one
    # in the last tenth of it (the distance left shrinks with the time left)
    assert found is None or int(found.group(1)) > 45000, found.group(0)
    assert found or "the rest was not still before its end" in log


def decks_with_dumps(tmp_path):
    """A copy of the decks that dumps every sphere's velocity and spin (id-sorted)
    before and after cessation, the reversal and the fast part's switch to gdot."""
    root = tmp_path / "decks"
    shutil.copytree(os.path.join(EXAMPLES, "reversal"), root / "examples" / "reversal")
    os.symlink(os.path.join(EXAMPLES, "packing"), root / "examples" / "packing")
    os.symlink(os.path.join(REPO, "potentials"), root / "potentials")
    deck = root / "examples" / "reversal"

    def dump(name):
        return (f"write_dump all custom {tmp_path}/{name}.dump id y vx vy vz omegax omegay "
                f"omegaz modify sort id format float %.17g\n")

    text = (deck / "in.reversal").read_text()
    for old, new in (("# ---- phase 2: rest", dump("before_cessation") + "# ---- phase 2: rest"),
                     ("variable        phase equal 2\n",
                      "variable        phase equal 2\n" + dump("after_cessation")),
                     ("variable        new_rate equal $(v_rate_from)\ninclude         rate.lmp\n",
                      "variable        new_rate equal $(v_rate_from)\n"
                      "if \"${k} == 1\" then \"" + dump("before_reversal").strip() + "\"\n"
                      "include         rate.lmp\n"
                      "if \"${k} == 1\" then \"" + dump("after_reversal").strip() + "\"\n")):
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    (deck / "in.reversal").write_text(text)
    fast = (deck / "fast_pre.lmp").read_text()
    old = "velocity        all ramp vx ${vlo} ${vhi} y $(ylo) $(yhi) sum yes units box\n"
    assert fast.count(old) == 1
    (deck / "fast_pre.lmp").write_text(fast.replace(old, dump("before_switch") + old +
                                                    dump("after_switch")))
    return str(deck)


def read_dump(path):
    """(columns as a dict of arrays, (ylo, yhi)) of a write_dump custom file."""
    lines = open(path).read().splitlines()
    start = lines.index(next(line for line in lines if line.startswith("ITEM: BOX BOUNDS")))
    ylo, yhi = (float(w) for w in lines[start + 2].split()[:2])
    header = next(line for line in lines if line.startswith("ITEM: ATOMS")).split()[2:]
    data = np.loadtxt(lines[lines.index(next(line for line in lines
                                             if line.startswith("ITEM: ATOMS"))) + 1:], ndmin=2)
    return {name: data[:, k] for k, name in enumerate(header)}, (ylo, yhi)


def profile(y, bounds, rate):
    """The affine profile rate (y - y_mid) of a shear along x."""
    return rate * (y - 0.5 * (bounds[0] + bounds[1]))


@pytest.mark.parametrize("flow_change, spin_reset", [("profile", "no"), ("rate", "no"),
                                                     ("profile", "yes"), ("rate", "yes")])
def test_flow_change_and_spin_reset_do_what_they_say(tmp_path, flow_change, spin_reset):
    deck = decks_with_dumps(tmp_path)
    table, _, _ = run_reversal(tmp_path, "r", words=("-var", "flow_change", flow_change,
                                                      "-var", "spin_reset", spin_reset),
                               deck=deck)
    moments = {}
    for name in ("switch", "cessation", "reversal"):
        moments[name] = [read_dump(tmp_path / f"{when}_{name}.dump")
                         for when in ("before", "after")]
    # the fast part's end: the profile goes from 3 gdot to gdot whatever flow_change says
    (a, bounds), (b, _) = moments["switch"]
    np.testing.assert_allclose(b["vx"] - a["vx"], profile(a["y"], bounds, GDOT * (1 - 3)),
                               atol=1e-12)
    # cessation: the profile of +gdot taken off (profile) or the velocities kept (rate);
    # reversal: the profile of -gdot put on, or not
    for name, change in (("cessation", -GDOT), ("reversal", -GDOT)):
        (a, bounds), (b, _) = moments[name]
        expected = profile(a["y"], bounds, change) if flow_change == "profile" else 0.0
        np.testing.assert_allclose(b["vx"] - a["vx"], expected, atol=1e-12, err_msg=name)
        np.testing.assert_array_equal(b["vy"], a["vy"])
        np.testing.assert_array_equal(b["vz"], a["vz"])
        spin = 0.0 if name == "cessation" else GDOT / 2    # the new flow's omega_z
        if spin_reset == "yes":
            assert np.all(b["omegax"] == 0) and np.all(b["omegay"] == 0)
            np.testing.assert_allclose(b["omegaz"], spin, rtol=1e-12, atol=0)
        else:
            for axis in "xyz":
                np.testing.assert_array_equal(b["omega" + axis], a["omega" + axis])
    # the spin column right after reversal (one step): the flow's with spin_reset yes
    first = np.flatnonzero(table["phase"] == 3)[0]
    if spin_reset == "yes":
        assert table["spin"][first] == pytest.approx(1.0, abs=0.02)
    else:
        assert abs(table["spin"][first]) < 0.5


# ---- bad input: (id, deck words, the deck's one line of error)
FPS = ("in.reversal: fast_pre_strain must be >= 0 and below pre_strain 0.08 (the pre-shear at "
       "gdot after it writes the points), not ")
CTRL = ("in.reversal: control stress needs flow_change profile and spin_reset no "
        "(stress_post.lmp starts the reversed shear with the profile put on), not ")
BAD = [
    ("fast_pre_strain above pre_strain", ("fast_pre_strain", "0.1"), FPS + "0.1"),
    ("fast_pre_strain equal to pre_strain", ("fast_pre_strain", "0.08"), FPS + "0.08"),
    ("fast_pre_strain negative", ("fast_pre_strain", "-0.01"), FPS + "-0.01"),
    ("fast_pre_rate zero", ("fast_pre_rate", "0"),
     "in.reversal: fast_pre_rate must be > 0 (the rate of the fast pre-shear over gdot), not 0"),
    ("fast_pre_rate negative", ("fast_pre_rate", "-5"),
     "in.reversal: fast_pre_rate must be > 0 (the rate of the fast pre-shear over gdot), not -5"),
    ("still_tol zero", ("still_tol", "0"),
     "in.reversal: still_tol must be > 0 (the displacement, in d, below which the rest counts "
     "as still), not 0"),
    ("still_tol negative", ("still_tol", "-1e-5"),
     "in.reversal: still_tol must be > 0 (the displacement, in d, below which the rest counts "
     "as still), not -1e-5"),
    ("rest_until_still maybe", ("rest_until_still", "maybe"),
     "in.reversal: rest_until_still is maybe; expected no or yes"),
    ("flow_change other", ("flow_change", "velocity"),
     "in.reversal: flow_change is velocity; expected profile or rate"),
    ("spin_reset maybe", ("spin_reset", "maybe"),
     "in.reversal: spin_reset is maybe; expected no or yes"),
    ("control stress with flow_change rate", ("control", "stress", "flow_change", "rate"),
     CTRL + "flow_change rate, spin_reset no"),
    ("control stress with spin_reset yes", ("control", "stress", "spin_reset", "yes"),
     CTRL + "flow_change profile, spin_reset yes"),
]


@pytest.mark.parametrize("words, text", [c[1:] for c in BAD], ids=[c[0] for c in BAD])
def test_bad_protocol_input_stops_with_its_message(tmp_path, words, text):
    pairs = [w for k in range(0, len(words), 2) for w in ("-var", words[k], words[k + 1])]
    plain = dict(TINY, fast_pre_strain=0.0, fast_pre_rate=1.0)    # the words given decide
    _, log, rc = run_reversal(tmp_path, "bad", plain, words=pairs, check=False)
    assert rc == 1
    assert text in log.splitlines(), log[-1500:]
    assert not (tmp_path / "bad.dat").exists()     # it stops before writing anything


def test_the_bad_input_table():
    ids = [c[0] for c in BAD]
    assert len(set(ids)) == len(ids)


def test_the_paper_scale_keeps_the_papers_lengths_and_lists_its_steps():
    paper = reversal.SCALES["paper"]
    assert (paper["pre_strain"], paper["rest_strain"]) == (6.0, 2.0) and paper["post_strain"] >= 1
    assert paper["rest_until_still"] and 0 < paper["fast_pre_strain"] < paper["pre_strain"]
    for rate in paper["rates"]:
        phases = reversal.phase_steps(paper, rate)
        per = rate * paper["dt"]
        # the strain of the two parts of the pre-shear adds up to the paper's 6
        strain = phases["fast"] * per * paper["fast_pre_rate"] + phases["pre"] * per
        assert strain == pytest.approx(paper["pre_strain"], rel=1e-4)
        # the rest: the measured time to stillness (a constant with its source), not 2/gdot
        assert phases["rest"] == round(reversal.REST_STILL_TIME / paper["dt"])
        assert phases["rest"] < round(paper["rest_strain"] / per)
    cost = dict(N=5000, procs=1, steps=500, seconds=0.175, seconds_per_step=3.5e-4, gdot=0.001,
                date="now", realisations=20,
                steps_per_realisation={f"{r:g}": reversal.protocol_steps(paper, r)
                                       for r in paper["rates"]},
                steps_per_phase={f"{r:g}": reversal.phase_steps(paper, r) for r in paper["rates"]},
                rest_still_time=reversal.REST_STILL_TIME,
                core_hours=reversal.core_hours(paper, 3.5e-4))
    text = reversal.cost_text(cost)
    phases = reversal.phase_steps(paper, 0.001)
    assert f"gdot 0.001: fast pre-shear {phases['fast']:,}, pre-shear {phases['pre']:,}, " \
           f"rest {phases['rest']:,}, reversed shear {phases['post']:,}; total " \
           f"{sum(phases.values()):,} steps" in text
    assert f"{cost['core_hours']:.0f} core-hours" in text


def test_measure_cost_takes_the_cpu_time_per_step(tmp_path):
    from lubcontact.reversal import cost as cost_module
    assert cost_module.cpu_use("Loop time of 1 on 1 procs\n33.3% CPU use with 1 MPI tasks") == \
        pytest.approx(0.333)
    settings = dict(reversal.SCALES["paper"], N=200)
    measured = cost_module.measure_cost(settings, str(tmp_path), steps=100, warmup=10)
    assert measured["steps"] == 100 and measured["N"] == 200
    assert 0 < measured["cpu_use"] <= 1.05
    assert measured["cpu_seconds_per_step"] == pytest.approx(
        measured["seconds_per_step"] * measured["cpu_use"])
    assert measured["core_hours"] == pytest.approx(
        reversal.core_hours(settings, measured["cpu_seconds_per_step"]))
    text = reversal.cost_text(measured)
    assert "of CPU time per step, which the estimate takes" in text
    assert "Steps per phase of one realisation:" in text and "rest until still" in text
