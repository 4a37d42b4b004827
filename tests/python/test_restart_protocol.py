"""The restart-protocol study (restart-protocol) on synthetic realisations (no LAMMPS)."""

import os

import numpy as np
import pytest

from conftest import rows_of
from lubcontact.reversal import cli, engines, restart_protocol as rp, runner

STRAINS = np.logspace(-5, -1, 17)       # 4 points a decade: every strain of the report
SCALE = {1: 0.9, 2: 1.1, 3: 1.0}        # per-seed factor of sigma^l after reversal
SPIN = {1: 0.2, 2: 0.4, 3: 0.3}


def table_text(seed, protocol):
    """A table in the deck's format: a pre-shear (s 1, s_l 0.5 over its second half),
    a rest, and after reversal sigma^l = SCALE (k + 0.1 log10 strain) (k by protocol),
    Z_hmin = 2 + log10 strain, spin = SPIN + protocol's k."""
    k = {"profile": 1.0, "rate": 2.0, "rate_spin": 3.0}[protocol]
    pre = np.linspace(0.1, 6, 10)
    rows = [(1, g, 1.0, 0.3 if i < 5 else 0.5, 3.0, 1.0) for i, g in enumerate(pre)]
    rows += [(2, g, 0.0, 0.0, 3.0, 0.0) for g in (0.5, 1.0)]
    rows += [(3, g, 0.7, SCALE[seed] * (k + 0.1 * np.log10(g)), 2 + np.log10(g),
              SPIN[seed] + k) for g in STRAINS]
    return "# phase strain s s_l Zhmin spin\n" + "\n".join(
        " ".join(f"{v:.10g}" for v in row) for row in rows) + "\n"


def fake_run_one(calls):
    """runner.run_one that writes what the deck would: a trunk's table, stop line and
    checkpoint at phase1_end; a branch's table (trunk rows first) and end line."""
    def run_one(settings, rate, seed, outdir, extra=(), image_prefix=None):
        words = runner.identity(list(extra))["variables"]
        calls.append((outdir, seed, list(extra)))
        os.makedirs(outdir, exist_ok=True)
        protocol = {("profile", "no"): "profile", ("rate", "no"): "rate",
                    ("rate", "yes"): "rate_spin"}.get((words.get("flow_change"),
                                                       words.get("spin_reset")), "profile")
        with open(os.path.join(outdir, f"r{seed}.dat"), "w") as f:
            f.write(table_text(seed, protocol))
        with open(os.path.join(outdir, f"log.r{seed}"), "w") as f:
            f.write(runner.STOP_LINE + " 2 at the end of phase 1 (x.state)\n"
                    if words.get("stop_after") == "pre_shear" else "reversal: done, output\n")
        if words.get("stop_after") == "pre_shear":
            with open(os.path.join(outdir, f"ckpt.r{seed}.state"), "w") as f:
                f.write("variable ck_label string phase1_end\n")
        return seed, os.path.join(outdir, f"r{seed}.dat"), 0.0
    return run_one


def test_the_tasks_trunks_first_and_their_words(tmp_path):
    out = str(tmp_path)
    settings, extra = rp.study_settings(2000, 2)
    groups = rp.cases(out, ["defaults", "legacy"], [1e-2, 5e-3], list(rp.PROTOCOLS), settings,
                      extra)
    tasks = rp.task_list(groups, 2)
    assert len(tasks) == 4 * 4 * 2
    engine = engines.Engine(jobs=2)
    for k, (case, seed) in enumerate(tasks):
        words, log = engines.task_words(case, seed, engine, resume=True)
        v = engines.var_pairs(words)
        assert v["N"] == "2000" and v["post_strain"] == "0.1" and v["set"] == "base"
        assert v["pre_strain"] == "6.0" and v["fast_pre_strain"] == "4.0"
        assert v["gdot"] == {"st0.01": "0.001", "st0.005": "0.0005"}[case["key"].split("/")[0]
                                                                       .split("_")[1]]
        legacy = case["key"].startswith("legacy")
        assert v.get("pair_options") == ("legacy_spin_offset yes" if legacy else None)
        group = os.path.dirname(case["dir"]) if case["key"].endswith("trunk") else \
            os.path.dirname(os.path.dirname(case["dir"]))
        trunk = os.path.join(group, "trunk")
        if case["key"].endswith("/trunk"):
            assert v["stop_after"] == "pre_shear" and "branch_from" not in v
            assert v["checkpoint"] == os.path.join(trunk, f"ckpt.r{seed}")
            assert "flow_change" not in v
        else:
            protocol = case["key"].split("/")[1]
            assert case["dir"] == os.path.join(group, protocol, f"gdot_{v['gdot']}")
            assert (v["flow_change"], v["spin_reset"]) == rp.PROTOCOLS[protocol]
            assert v["branch_from"] == os.path.join(trunk, f"ckpt.r{seed}")
            assert v["checkpoint"] == os.path.join(case["dir"], f"ckpt.r{seed}")
            assert "stop_after" not in v and "resume" not in v
            # its trunk of the same seed comes before it
            assert tasks.index(([c for c, s in tasks if c["dir"] == trunk][0], seed)) < k
            assert log == os.path.join(case["dir"], f"log.r{seed}")


def test_it_runs_each_trunk_once_and_resumes_what_was_killed(tmp_path, monkeypatch, capsys):
    out = str(tmp_path)
    calls = []
    monkeypatch.setattr(runner, "run_one", fake_run_one(calls))
    args = ["--out", out, "--realisations", "2", "--models", "defaults", "--jobs", "2"]
    assert rp.main(args) == 0
    group = os.path.join(out, "defaults_st0.01")
    trunk = os.path.join(group, "trunk")
    assert sorted((d, s) for d, s, _ in calls) == sorted(
        [(trunk, 1), (trunk, 2)] + [(os.path.join(group, p, "gdot_0.001"), s)
                                    for p in rp.PROTOCOLS for s in (1, 2)])
    for d, s, _ in calls[:2]:
        assert d == trunk
    assert os.path.exists(runner.words_file(os.path.join(group, "rate", "gdot_0.001"), 2))
    assert os.path.exists(os.path.join(out, "restart_protocol.md"))
    assert os.path.getsize(os.path.join(out, "restart_protocol.png")) > 0
    # again: nothing to run
    calls.clear()
    assert rp.main(args) == 0 and calls == []
    # a killed branch (its own checkpoint, no end line) continues from its checkpoint;
    # a killed trunk too, and its branches of that seed then run from it
    rate = os.path.join(group, "rate", "gdot_0.001")
    with open(os.path.join(rate, "log.r1"), "w") as f:
        f.write("in.reversal: continuing\n")
    open(os.path.join(rate, "ckpt.r1.state"), "w").close()
    with open(os.path.join(trunk, "ckpt.r2.state"), "w") as f:
        f.write("variable ck_label string phase1_loop\n")
    assert rp.main(args) == 0
    ran = {(d, s): runner.identity(words)["variables"] for d, s, words in calls}
    ran_words = {(d, s): words for d, s, words in calls}
    assert set(ran) == {(rate, 1), (trunk, 2)}
    assert ran_words[(rate, 1)][-2:] == ["resume", "yes"]
    assert "branch_from" not in ran_words[(rate, 1)]
    assert ran_words[(trunk, 2)][-2:] == ["resume", "yes"]
    assert ran[(trunk, 2)]["stop_after"] == "pre_shear"
    assert os.path.exists(os.path.join(rate, "log.r1.1"))      # the killed run's log kept


def test_no_run_refuses_naming_the_unfinished(tmp_path, monkeypatch, capsys):
    out = str(tmp_path)
    monkeypatch.setattr(runner, "run_one", fake_run_one([]))
    args = ["--out", out, "--realisations", "2", "--models", "legacy", "--protocols", "rate"]
    assert rp.main(args) == 0
    assert rp.main(args + ["--no-run"]) == 0
    folder = os.path.join(out, "legacy_st0.01", "rate", "gdot_0.001")
    with open(os.path.join(folder, "log.r2"), "w") as f:
        f.write("Step\n")
    os.remove(os.path.join(folder, "r1.dat"))
    with pytest.raises(SystemExit) as refused:
        rp.main(args + ["--no-run"])
    said = str(refused.value)
    assert os.path.join(folder, "r1.dat") + " (missing)" in said
    assert os.path.join(folder, "log.r2") + " (no 'reversal: done')" in said
    assert "without --no-run" in said


def cell(text):
    mean, se = text.split(" ± ")
    return float(mean), float(se)


def test_the_report_s_numbers(tmp_path, monkeypatch):
    out = str(tmp_path)
    monkeypatch.setattr(runner, "run_one", fake_run_one([]))
    assert rp.main(["--out", out, "--realisations", "3", "--models", "defaults",
                    "--stokes", "5e-3"]) == 0
    rows = rows_of(os.path.join(out, "restart_protocol.md"))
    header = rows["protocol"][0]
    col = {h: header.index(h) for _, h in rp.COLUMNS}
    got = {}
    for row in rows["rate_spin"]:
        if row[1] == "steady" or "point at" in row[1]:      # not the differences' rows
            got[row[1].split(" ")[0]] = row
    seeds = (1, 2, 3)
    for g in ("1e-05", "0.001", "0.1"):
        row = got[g]
        assert row[2] == "3"
        s_l = np.array([SCALE[s] * (3.0 + 0.1 * np.log10(float(g))) for s in seeds])
        # steady sigma^l: 0.5 (the second half of the pre-shear), steady sigma 1
        for key, expect in (("sigma^l / steady sigma^l", s_l / 0.5),
                            ("sigma^l / steady sigma", s_l / 1.0)):
            mean, se = cell(row[col[key]])
            assert mean == pytest.approx(expect.mean(), rel=2e-3)
            assert se == pytest.approx(expect.std(ddof=1) / np.sqrt(3), rel=0.05)   # 2 digits
        assert cell(row[col["Z_hmin"]]) == pytest.approx((2 + np.log10(float(g)), 0), abs=1e-9)
        spin = np.array([SPIN[s] + 3.0 for s in seeds])
        assert cell(row[col["spin"]])[0] == pytest.approx(spin.mean(), rel=2e-3)
        assert row[1] == f"{float(g):g} (point at {float(g):.3g})"
    steady = got["steady"]
    assert cell(steady[col["sigma^l / steady sigma"]]) == pytest.approx((0.5, 0), abs=1e-9)
    assert cell(steady[col["spin"]]) == pytest.approx((1.0, 0), abs=1e-9)
    # the profile protocol's rows are its own (k 1)
    profile = {r[1].split(" ")[0]: r for r in rows["profile"] if r[1] != "strain after reversal"}
    assert cell(profile["0.1"][col["sigma^l / steady sigma"]])[0] == pytest.approx(
        np.mean([SCALE[s] * 0.9 for s in seeds]), rel=2e-3)


def test_the_paired_differences_and_holm_s_flags(tmp_path, monkeypatch):
    out = str(tmp_path)
    monkeypatch.setattr(runner, "run_one", fake_run_one([]))
    assert rp.main(["--out", out, "--realisations", "3", "--models", "defaults",
                    "--stokes", "5e-3"]) == 0
    text = open(os.path.join(out, "restart_protocol.md")).read()
    # 2 protocols x 5 strains x 4 columns; only the spins differ deterministically (by k - 1,
    # the same for every seed: p = 0); sigma^l's difference, 4 SCALE (k 3 against 1, over
    # 0.5), is far from zero but, over 3 seeds and 40 tests, not flagged
    assert "The family of paired differences: 40 tested, 10 flagged" in text
    rows = [r for r in rows_of(os.path.join(out, "restart_protocol.md"))["rate_spin"]
            if r[1] == "0.001"]
    assert len(rows) == 1
    header = next(r for r in rows_of(os.path.join(out, "restart_protocol.md"))["protocol"]
                  if "n" not in r)
    col = {h: header.index(h) for _, h in rp.COLUMNS}
    row = rows[0]
    seeds = (1, 2, 3)
    diff = np.array([SCALE[s] * 2.0 / 0.5 for s in seeds])
    mean, se = cell(row[col["sigma^l / steady sigma^l"]])
    assert mean == pytest.approx(diff.mean(), rel=2e-3)
    assert se == pytest.approx(diff.std(ddof=1) / np.sqrt(3), rel=0.05)
    assert not row[col["sigma^l / steady sigma^l"]].startswith("**")
    spin = row[col["spin"]]
    assert spin.startswith("**") and cell(spin.strip("*")) == pytest.approx((2.0, 0.0), abs=1e-12)
    assert row[col["Z_hmin"]] == "0 ± 0"


@pytest.mark.parametrize("words, said", [
    (["--models", "defaults,stock"], "--models defaults,stock: 'stock' is not one of"),
    (["--protocols", "rate,reverse"], "--protocols rate,reverse: 'reverse' is not one of"),
    (["--stokes", "1e-2,0"], "--stokes 1e-2,0: '0' is not a positive number"),
    (["--stokes=-1e-2"], "--stokes -1e-2: '-1e-2' is not a positive number"),
    (["--stokes", "fast"], "--stokes fast: 'fast' is not a positive number"),
    (["--protocols", "rate,rate"], "--protocols rate,rate: an item given twice"),
    (["--realisations", "0"], "--realisations 0: expected 1 or more"),
    (["--override", "flow_change", "rate"], "--override flow_change rate: restart-protocol "
                                            "sets flow_change itself"),
    ([], "the following arguments are required: --out"),
])
def test_bad_options_are_refused_naming_the_option(tmp_path, words, said, capsys, monkeypatch):
    monkeypatch.setattr(runner, "run_one", fake_run_one([]))     # were one not refused
    out = ["--out", str(tmp_path / "o")] if words else []
    with pytest.raises(SystemExit) as refused:
        rp.main(out + words)
    assert refused.value.code == 2 and said in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_it_is_a_subcommand_of_the_driver(capsys):
    with pytest.raises(SystemExit):
        cli.main(["restart-protocol", "--help"])
    assert "--protocols" in capsys.readouterr().out
