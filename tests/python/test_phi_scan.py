"""The volume-fraction scan (phi-scan) on synthetic realisations (no LAMMPS)."""

import json
import os

import numpy as np
import pytest

from lubcontact.reversal import cli, measure, phi_scan
from conftest import rows_of
from test_reversal import synthetic_reversal

# per-seed offsets of every steady value: their mean is 0, their SE known
NOISE = np.array([-0.03, -0.01, 0.01, 0.03])
SE = np.std(NOISE, ddof=1) / 2


def share(phi):
    """The synthetic contact share: linear in phi, 0.3 at 0.47 + 0.02, 0.6 at 0.53."""
    return 0.6 + (phi - 0.53) * 0.3 / 0.06


def steady_values(phi, seed):
    d = NOISE[seed - 1]
    return dict(s_c=share(phi) + d, Zc_P=3.0 * share(phi) + d, A_xy=-0.5 * (phi - 0.45) + d,
                s_lo=0.2 + d, s_lc=0.2, P_c=0.9 - phi + d, s=1.0 + 0.2 * (phi - 0.5) + d / 10)


def write_phi(out, phi, seeds=(1, 2, 3, 4), done=(1, 2, 3, 4)):
    """out/phi_<phi>/gdot_0.001/r<seed>.dat in the deck's format (test_reversal's
    synthetic reversal, its pre-shear's steady values those of steady_values)."""
    folder = phi_scan.case_dir(out, phi)
    os.makedirs(folder, exist_ok=True)
    for seed in seeds:
        table, _, _, _, (n1, _, _) = synthetic_reversal()
        table["Zc_P"] = table["Zc"].copy()
        for column, value in steady_values(phi, seed).items():
            table[column][:n1] = value
        names = list(table)
        np.savetxt(os.path.join(folder, f"r{seed}.dat"),
                   np.column_stack([table[n] for n in names]), header=" ".join(names))
        with open(os.path.join(folder, f"log.r{seed}"), "w") as f:
            f.write("reversal: done, output in r.dat\n" if seed in done else "Step\n")
    return folder


def mean_se(cell):
    mean, se = cell.split(" ± ")
    return float(mean), float(se)


PHIS = tuple(float(p) for p in phi_scan.PHIS.split(","))


def test_means_standard_errors_and_the_table(tmp_path, capsys):
    out = str(tmp_path)
    for phi in PHIS:
        write_phi(out, phi)
    assert phi_scan.main(["--no-run", "--out", out]) == 0
    assert "phi-scan: wrote" in capsys.readouterr().out
    rows = rows_of(os.path.join(out, "phi_scan.md"))
    header = rows["phi"][0]
    assert header[:2] == ["phi", "n"]
    assert header[2:] == [q.heading for q in phi_scan.QUANTITIES]
    col = {q.key: header.index(q.heading) for q in phi_scan.QUANTITIES}
    assert rows["paper"][0][col["Zc_P_steady"]] == "about 1.5 (1.5 ± 0.3)"
    row = rows["0.50"][0]
    assert row[1] == "4"
    # sigma^c / sigma: s_c / s per seed, averaged
    per = [steady_values(0.5, s)["s_c"] / steady_values(0.5, s)["s"] for s in (1, 2, 3, 4)]
    mean, se = mean_se(row[col["contact_share"]])
    assert mean == pytest.approx(np.mean(per), rel=2e-3)
    assert se == pytest.approx(np.std(per, ddof=1) / 2, rel=0.05)
    assert mean_se(row[col["Zc_P_steady"]]) == pytest.approx((3 * share(0.5), SE), rel=2e-2)
    assert mean_se(row[col["A_xy_steady"]]) == pytest.approx((-0.025, SE), rel=2e-2)
    eta = [steady_values(0.5, s)["s"] / (measure.ETA_F * 0.001) for s in (1, 2, 3, 4)]
    assert mean_se(row[col["eta_r"]])[0] == pytest.approx(np.mean(eta), rel=2e-3)
    assert os.path.getsize(os.path.join(out, "phi_scan.png")) > 0
    # the crossings of the table's means and the offsets they imply
    est = phi_scan.phi_estimates(out, PHIS, 4)
    for level, paper in ((0.6, "0.54"), (0.3, "0.47")):
        (c,) = phi_scan.crossings(est, "contact_share", level)
        row = rows[f"{level:g}"][0]
        assert row[1] == paper and row[2] == f"{c.phi:.4f} ± {c.se:.2g}"
        assert row[3] == f"{float(paper) - c.phi:+.4f} ± {c.se:.2g}"
    assert 0.52 < phi_scan.crossings(est, "contact_share", 0.6)[0].phi < 0.54


def est_of(values):
    """{phi: {"contact_share": Estimate}} of {phi: (mean, se)}."""
    return {phi: {"contact_share": measure.Estimate(m, s, 4)} for phi, (m, s) in values.items()}


def test_crossing_interpolation_and_its_error():
    est = est_of({0.50: (0.4, 0.02), 0.52: (0.5, 0.01), 0.54: (0.7, 0.03)})
    (c,) = phi_scan.crossings(est, "contact_share", 0.6)
    assert (c.lo, c.hi) == (0.52, 0.54)
    assert c.phi == pytest.approx(0.53)
    # the error, to first order: the crossing moved by each phi's SE alone (a small
    # fraction k of it, the move scaled back), added in quadrature
    def moved(m52, m54):
        e = est_of({0.52: (m52, 0), 0.54: (m54, 0)})
        return phi_scan.crossings(e, "contact_share", 0.6)[0].phi - 0.53
    k = 1e-3
    expect = np.hypot(moved(0.5 + k * 0.01, 0.7), moved(0.5, 0.7 + k * 0.03)) / k
    assert c.se == pytest.approx(expect, rel=1e-3)
    (low,) = phi_scan.crossings(est, "contact_share", 0.45)
    assert low.phi == pytest.approx(0.51)
    # a scanned phi on the level: one crossing, at it
    (on,) = phi_scan.crossings(est, "contact_share", 0.5)
    assert on.phi == pytest.approx(0.52)
    # a level no pair brackets: none, and the side it lies on
    assert phi_scan.crossings(est, "contact_share", 0.8) == []
    assert phi_scan.outside_text(est, "contact_share", 0.8) == \
        "outside the scan (below 0.8 at every phi)"
    assert phi_scan.outside_text(est, "contact_share", 0.3) == \
        "outside the scan (above 0.3 at every phi)"
    # not monotonic: every crossing, in the order of phi
    est = est_of({0.50: (0.4, 0), 0.52: (0.7, 0), 0.54: (0.5, 0)})
    assert [round(c.phi, 4) for c in phi_scan.crossings(est, "contact_share", 0.6)] == \
        [0.5133, 0.53]


def test_offsets_and_the_statements_at_the_crossing():
    share = {0.45: (0.25, 0.02), 0.47: (0.35, 0.02), 0.52: (0.5, 0.02), 0.54: (0.8, 0.02)}
    est = est_of(share)
    for phi, zc in ((0.52, 1.0), (0.54, 2.0), (0.45, 0.5), (0.47, 0.7)):
        est[phi]["Zc_P_steady"] = measure.Estimate(zc, 0.05, 4)
        est[phi]["A_xy_steady"] = measure.Estimate(-0.2, 0.0, 4)
    cal = phi_scan.calibrate(est)
    c60, c30 = cal.crossings[0.54][0], cal.crossings[0.47][0]
    assert c60.phi == pytest.approx(0.52 + 0.02 / 3) and c30.phi == pytest.approx(0.46)
    assert cal.offsets[0.54] == pytest.approx((0.04 / 3, c60.se))
    assert cal.offsets[0.47] == pytest.approx((0.01, c30.se))
    assert cal.agree is True        # 0.0033 apart, within 2 x 0.003
    # at the crossing: a third of the way from 0.52 to 0.54
    assert cal.at["Zc_P_steady"].mean == pytest.approx(1 + 1 / 3)
    # its SE: the two phis' and the crossing's own (Z_c's slope times its SE)
    assert cal.at["Zc_P_steady"].se == pytest.approx(
        np.sqrt((2 / 3 * 0.05) ** 2 + (0.05 / 3) ** 2 + (50 * c60.se) ** 2))
    lines = phi_scan.table_lines(est, cal)
    verdict = {line.split(" | ")[0].lstrip("| "): line.rstrip(" |").split(" | ")[-1]
               for line in lines if line.startswith("| ")}
    assert verdict["Z_c (above 1e-6 of P)"] == "yes"
    assert verdict["A_12"] == "no"
    assert verdict["eta / eta_f"] == "-"
    assert "The two offsets agree within two combined standard errors." in lines
    assert lines[-1] == ("There the paper's steady statements do not hold together: "
                         "not A_12; not measured: sigma^l opening / closing, P^c / P.")
    for phi in (0.52, 0.54):
        est[phi].update(A_xy_steady=measure.Estimate(-0.01, 0.0, 4),
                        open_close_ratio=measure.Estimate(1.1, 0.1, 4))
    assert phi_scan.table_lines(est, phi_scan.calibrate(est))[-1] == \
        "There the paper's steady statements do not hold together: not measured: P^c / P."
    for phi in (0.52, 0.54):
        est[phi]["Pc_share"] = measure.Estimate(0.9, 0.1, 4)
    assert phi_scan.table_lines(est, phi_scan.calibrate(est))[-1] == \
        "There the paper's steady statements hold together."
    # one offset far off: they differ
    est[0.45]["contact_share"] = measure.Estimate(0.20, 0.001, 4)
    est[0.47]["contact_share"] = measure.Estimate(0.32, 0.001, 4)
    cal = phi_scan.calibrate(est)
    assert cal.offsets[0.47][0] == pytest.approx(0.47 - (0.45 + 0.02 / 1.2))
    assert cal.agree is False
    assert "The two offsets differ by more than two combined standard errors." in \
        phi_scan.table_lines(est, cal)
    # the paper's 0.6 outside the scan: no statements read there
    est = est_of({0.45: (0.2, 0.01), 0.47: (0.35, 0.01)})
    cal = phi_scan.calibrate(est)
    lines = phi_scan.table_lines(est, cal)
    assert "| 0.6 | 0.54 | outside the scan (below 0.6 at every phi) | - |" in lines
    assert cal.at == {} and cal.agree is None
    assert "Ours reads the paper's contact share of 0.6 at no phi of the scan." in lines


@pytest.mark.parametrize("phis,said", [
    ("0.5x", "'0.5x' is not a decimal number"), ("0.50;0.52", "is not a decimal number"),
    ("0.7", "0.7 is outside (0, 0.64)"), ("0", "0 is outside (0, 0.64)"),
    ("0.64", "0.64 is outside (0, 0.64)"), ("0.5,0.50", "a phi given twice")])
def test_bad_phis_are_refused_naming_the_option(phis, said, capsys):
    with pytest.raises(SystemExit) as e:
        phi_scan.main(["--no-run", "--phis", phis])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "--phis" in err and said in err


def test_no_run_names_the_realisations_that_did_not_finish(tmp_path):
    out = str(tmp_path)
    write_phi(out, 0.50)
    write_phi(out, 0.52, seeds=(1, 2, 3), done=(1, 3))
    with pytest.raises(SystemExit) as e:
        phi_scan.main(["--no-run", "--out", out, "--phis", "0.50,0.52"])
    said = str(e.value.code)
    folder = phi_scan.case_dir(out, 0.52)
    assert said.startswith("phi-scan: these realisations did not finish: ")
    assert os.path.join(folder, "log.r2") + " (no 'reversal: done')" in said
    assert os.path.join(folder, "r4.dat") + " (missing)" in said
    assert phi_scan.case_dir(out, 0.50) not in said
    assert not os.path.exists(os.path.join(out, "phi_scan.md"))
    # fewer realisations read: those that finished suffice
    write_phi(out, 0.52, seeds=(2,))
    assert phi_scan.main(["--no-run", "--out", out, "--phis", "0.50,0.52",
                          "--realisations", "3"]) == 0


# words.r1.json of the lead's phi 0.50 run of the scan (results/phi_scan/run.sh: the
# driver's --scale paper with the overrides of phi_scan.SETTINGS, N 2000, 4 realisations)
LEAD_WORDS = {"variables": {
    "N": "2000", "dt": "0.001", "fast_pre_rate": "5.0", "fast_pre_strain": "4.0",
    "gdot": "0.001", "npoints": "60", "per_decade": "2", "phi": "0.5", "post_rate": "1.0",
    "post_strain": "0.1", "pre_strain": "6.0", "ramp": "no", "ramp_floor": "0.001",
    "ramp_stiffness": "no", "ramp_strain": "0.01", "rest_strain": "0.01",
    "rest_until_still": "yes", "seed": "1", "set": "base"}, "others": []}


def test_the_scan_runs_the_driver_with_the_words_of_the_lead_s_runs(tmp_path, capsys):
    out = str(tmp_path)
    words = phi_scan.driver_args(0.5, out, jobs=2)
    assert words[words.index("--out") + 1] == os.path.join(out, "phi_0.50")
    assert words[-1] == "--resume"
    # the driver itself, printing the commands instead of running them, writes the words
    assert cli.main(words + ["--print-command"]) == 0
    assert "-var phi 0.5 " in capsys.readouterr().out
    with open(os.path.join(phi_scan.case_dir(out, 0.5), "words.r1.json")) as f:
        assert json.load(f) == LEAD_WORDS
    assert phi_scan.phi_name(0.505) == "0.505" and phi_scan.phi_name(0.5) == "0.50"
    # the words the scan expects are those, from the driver's own settings code
    assert phi_scan.scan_identity(0.5, out, 2000, 1) == LEAD_WORDS


def test_realisations_of_other_settings_are_refused(tmp_path, capsys):
    out = str(tmp_path)
    folder = write_phi(out, 0.50)
    for seed in (1, 2, 3, 4):       # what a scan at N 2000 wrote
        with open(os.path.join(folder, f"words.r{seed}.json"), "w") as f:
            json.dump(phi_scan.scan_identity(0.5, out, 2000, seed), f)
    assert phi_scan.main(["--no-run", "--out", out, "--phis", "0.50"]) == 0
    capsys.readouterr()
    # the same folders read as a scan at N 400: refused, naming them, before running
    for more in ([], ["--no-run"]):
        with pytest.raises(SystemExit) as e:
            phi_scan.main(more + ["--out", out, "--phis", "0.50", "--N", "400"])
        assert e.value.code == 2
        err = capsys.readouterr().err
        assert "holds realisations of other settings" in err
        assert all(os.path.join(folder, f"words.r{s}.json") in err for s in (1, 2, 3, 4))



def test_a_failed_driver_run_ends_the_scan_naming_its_log(tmp_path, monkeypatch):
    calls = []

    class Done:
        returncode = 1

    def fake_run(command, **kwargs):
        calls.append(command)
        kwargs["stdout"].write("Traceback: the driver failed\n")
        return Done()
    monkeypatch.setattr(phi_scan.subprocess, "run", fake_run)
    with pytest.raises(SystemExit) as e:
        phi_scan.main(["--out", str(tmp_path), "--phis", "0.47,0.50", "--jobs", "2"])
    log = os.path.join(str(tmp_path), "phi_0.47.log")
    assert str(e.value.code) == f"phi-scan: phi 0.47: the driver failed (exit code 1), see {log}"
    assert len(calls) == 1          # not on to 0.50
    assert calls[0][1:3] == ["-m", "lubcontact.reversal"]
    assert calls[0][3:] == phi_scan.driver_args(0.47, str(tmp_path), jobs=2)
    assert "the driver failed" in open(log).read()
