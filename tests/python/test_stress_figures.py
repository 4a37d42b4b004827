"""The rate- against stress-control comparison of the reversal
(lubcontact.reversal.stress_figures), from small synthetic tables: what it
averages and plots, the normalisations sigma_ss/sigma and gdot/gdot_ss, the
strain axis, and --upto."""

import csv
import os

import matplotlib
import numpy as np
import pytest
from matplotlib.figure import Figure

from lubcontact.reversal import stress_figures

matplotlib.use("Agg")

NPRE = 6                      # rate-controlled points of phase 1 (in both controls)
SEEDS = (1, 2, 3)
RATE_STRAINS = np.logspace(-4, 0, 9)          # the rate-controlled run's reversed points
STRESS_STRAINS = np.logspace(-4.5, 0.2, 14)   # the stress-controlled run's: another grid
COLUMNS = ("phase", "strain", "s", "rate", "Zc", "Zhmin", "A_xy")


# each seed's known curves after reversal, all linear in log10(strain) so that
# interpolation in log strain (what the module does) reproduces them exactly
def sigma_ss_over_sigma(seed, strain):
    return 1.0 + 0.1 * seed + 0.3 * (np.log10(strain) + 4)


def gdot_over_gdot_ss(seed, strain):
    return 0.8 + 0.05 * seed + 0.25 * (np.log10(strain) + 4)


def micro(seed, strain, control):
    base = {"Zc": 2.0, "Zhmin": 5.0, "A_xy": 0.1}
    shift = 0.0 if control == "rate" else 0.01
    return {c: b + shift + 0.02 * seed + 0.1 * (np.log10(strain) + 4) for c, b in base.items()}


def sigma_ss(seed):
    return 0.5 + 0.1 * seed


def gdot_ss(seed):
    return 0.7 + 0.1 * seed


def write_table(path, columns):
    n = len(columns["phase"])
    with open(path, "w") as f:
        f.write("# " + " ".join(COLUMNS) + "\n")
        for k in range(n):
            f.write(" ".join(f"{columns[c][k]:.10g}" for c in COLUMNS) + "\n")


def rate_table(seed, upto=None):
    """Phase 1: the first half of its points far from steady (a wrong half would show),
    rest, and the reversed points (strain 0 first, which the module drops)."""
    strain3 = np.concatenate([[0.0], RATE_STRAINS])
    if upto is not None:                      # a run cut short after its point at upto
        strain3 = strain3[strain3 <= upto * 1.001]
    s1 = np.array([9.0] * (NPRE // 2) + [sigma_ss(seed)] * (NPRE - NPRE // 2))
    s3 = np.where(strain3 > 0, sigma_ss(seed) / sigma_ss_over_sigma(seed, np.maximum(strain3, 1e-9)),
                  -1.0)
    m3 = micro(seed, np.maximum(strain3, 1e-9), "rate")
    cols = dict(phase=[1] * NPRE + [2] * 3 + [3] * len(strain3),
                strain=list(np.linspace(0.2, 1.2, NPRE)) + [0.1, 0.2, 0.3] + list(strain3),
                s=list(s1) + [0.0] * 3 + list(s3),
                rate=[1.0] * NPRE + [0.0] * 3 + [1.0] * len(strain3))
    for c in ("Zc", "Zhmin", "A_xy"):
        cols[c] = [1.0] * (NPRE + 3) + list(m3[c])
    return cols


def stress_table(seed, upto=None):
    """Phase 1: NPRE rate-controlled points at rate 1, then the stress-controlled
    pre-shear, whose mean rate is gdot_ss (its points spread about it), rest, reversal."""
    strain3 = np.concatenate([[0.0], STRESS_STRAINS])
    if upto is not None:                      # a run cut short after its first point past upto
        strain3 = strain3[:np.argmax(strain3 >= upto) + 1]
    held = gdot_ss(seed) + np.array([-0.1, 0.1, -0.05, 0.05, 0.0])
    rate3 = np.where(strain3 > 0, gdot_ss(seed) * gdot_over_gdot_ss(seed, np.maximum(strain3, 1e-9)),
                     -1.0)
    m3 = micro(seed, np.maximum(strain3, 1e-9), "stress")
    n1 = NPRE + len(held)
    cols = dict(phase=[1] * n1 + [2] * 3 + [3] * len(strain3),
                strain=list(np.linspace(0.2, 2.2, n1)) + [0.1, 0.2, 0.3] + list(strain3),
                s=[1.0] * (n1 + 3 + len(strain3)),
                rate=[1.0] * NPRE + list(held) + [0.0] * 3 + list(rate3))
    for c in ("Zc", "Zhmin", "A_xy"):
        cols[c] = [1.0] * (n1 + 3) + list(m3[c])
    return cols


def make_dirs(tmp_path, done=True, upto=None, short_seed=None):
    """RATE and STRESS folders with r<seed>.dat and log.r<seed> ('reversal: done' when done);
    short_seed's runs stop at a tenth of upto."""
    dirs = []
    for name, builder in (("rate", rate_table), ("stress", stress_table)):
        d = tmp_path / name
        d.mkdir()
        for seed in SEEDS:
            cut = upto if seed != short_seed else upto / 10
            write_table(d / f"r{seed}.dat", builder(seed, cut))
            (d / f"log.r{seed}").write_text("reversal: done\n" if done else "cut short\n")
        dirs.append(str(d))
    return dirs


def expected(fn, grid, *extra):
    rows = np.array([fn(seed, grid, *extra) for seed in SEEDS])
    return rows.mean(axis=0), rows.std(axis=0, ddof=1) / np.sqrt(len(SEEDS))


def test_compare_normalises_each_control_by_its_own_steady_state(tmp_path):
    rate_dir, stress_dir = make_dirs(tmp_path)
    result = stress_figures.compare(rate_dir, stress_dir)
    assert result["seeds"] == list(SEEDS)
    # the strain axis: the rate-controlled run's reversed strains, strain 0 left out
    np.testing.assert_allclose(result["strain"], RATE_STRAINS, rtol=1e-9)
    for control, fn in (("rate", sigma_ss_over_sigma), ("stress", gdot_over_gdot_ss)):
        mean, se = expected(fn, RATE_STRAINS)
        np.testing.assert_allclose(result[control][0], mean, rtol=1e-8)
        np.testing.assert_allclose(result[control][1], se, rtol=1e-6)
    for c in stress_figures.MICRO:
        for control in ("rate", "stress"):
            mean, _ = expected(lambda seed, g: micro(seed, g, control)[c], RATE_STRAINS)
            np.testing.assert_allclose(result[f"{c}_{control}"][0], mean, rtol=1e-8)


def test_the_steady_values_are_the_documented_means():
    t = rate_table(2)
    table = {c: np.array(v, dtype=float) for c, v in t.items()}
    assert stress_figures.steady_stress(table) == pytest.approx(sigma_ss(2))
    # only the first pre_rows points of phase 1 count, then their second half
    table["s"][NPRE - 1] = 100.0
    assert stress_figures.steady_stress(table, pre_rows=NPRE - 1) == pytest.approx(
        np.mean(table["s"][(NPRE - 1) // 2:NPRE - 1]))


def captured_figures(monkeypatch):
    figs = []
    save = Figure.savefig

    def record(self, *args, **kwargs):
        figs.append(self)
        return save(self, *args, **kwargs)
    monkeypatch.setattr(Figure, "savefig", record)
    return figs


def curves(ax):
    return {ln.get_label(): ln for ln in ax.get_lines() if not ln.get_label().startswith("_")}


def test_the_figure_plots_both_ratios_against_log_strain(tmp_path, monkeypatch):
    rate_dir, stress_dir = make_dirs(tmp_path)
    figs = captured_figures(monkeypatch)
    result = stress_figures.compare(rate_dir, stress_dir)
    path = stress_figures.draw(result, str(tmp_path / "fig.png"))
    assert os.path.getsize(path) > 0 and len(figs) == 1
    axes = figs[0].axes
    assert len(axes) == 1 + len(stress_figures.MICRO)
    lines = list(curves(axes[0]).values())
    assert len(lines) == 2
    rate_line = [ln for ln in lines if "rate control" in ln.get_label()][0]
    stress_line = [ln for ln in lines if "stress control" in ln.get_label()][0]
    for line, fn in ((rate_line, sigma_ss_over_sigma), (stress_line, gdot_over_gdot_ss)):
        np.testing.assert_allclose(line.get_xdata(), RATE_STRAINS, rtol=1e-9)
        np.testing.assert_allclose(line.get_ydata(), expected(fn, RATE_STRAINS)[0], rtol=1e-8)
    for ax in axes:
        assert ax.get_xscale() == "log" and ax.get_xlabel() == "strain after reversal"
    for ax, c in zip(axes[1:], stress_figures.MICRO):
        assert ax.get_ylabel() == c
        got = curves(ax)
        for control in ("rate", "stress"):
            mean, _ = expected(lambda seed, g: micro(seed, g, control)[c], RATE_STRAINS)
            np.testing.assert_allclose(got[f"{control} control"].get_ydata(), mean, rtol=1e-8)


def test_the_drivers_rate_figure_normalises_by_the_stress_controlled_pre_shear(tmp_path, monkeypatch):
    figs = captured_figures(monkeypatch)
    tables = [{c: np.array(v, dtype=float) for c, v in stress_table(seed).items()} for seed in SEEDS]
    stress_figures.rate_figure({"St 0.03": tables}, NPRE, str(tmp_path / "rate.png"))
    ax = figs[0].axes[0]
    line = curves(ax)["St 0.03 (3 realisations)"]
    np.testing.assert_allclose(line.get_xdata(), STRESS_STRAINS, rtol=1e-9)
    np.testing.assert_allclose(line.get_ydata(), expected(gdot_over_gdot_ss, STRESS_STRAINS)[0],
                               rtol=1e-8)
    assert ax.get_xscale() == "log" and ax.get_xlabel() == "strain after reversal"


def test_without_upto_unfinished_runs_are_not_read(tmp_path):
    rate_dir, stress_dir = make_dirs(tmp_path, done=False)
    assert stress_figures.realisations(rate_dir) == {}
    with pytest.raises(SystemExit, match="fewer than 2 seeds"):
        stress_figures.compare(rate_dir, stress_dir)


def test_upto_reads_runs_cut_short_that_reach_it_and_cuts_the_grid(tmp_path):
    upto = 0.01
    rate_dir, stress_dir = make_dirs(tmp_path, done=False, upto=upto, short_seed=3)
    assert sorted(stress_figures.realisations(rate_dir, upto)) == [1, 2]    # seed 3 stops short
    result = stress_figures.compare(rate_dir, stress_dir, upto)
    assert result["seeds"] == [1, 2]
    grid = RATE_STRAINS[RATE_STRAINS <= upto * 1.001]
    np.testing.assert_allclose(result["strain"], grid, rtol=1e-9)
    rows = np.array([gdot_over_gdot_ss(seed, grid) for seed in (1, 2)])
    np.testing.assert_allclose(result["stress"][0], rows.mean(axis=0), rtol=1e-8)


def test_a_run_that_ends_before_the_grid_is_refused(tmp_path):
    rate_dir, stress_dir = make_dirs(tmp_path)
    short = {c: np.array(v) for c, v in stress_table(2, upto=0.01).items()}
    write_table(os.path.join(stress_dir, "r2.dat"), short)     # finished, but only to 0.01
    with pytest.raises(SystemExit, match="stress-controlled run of seed 2 ends at strain 0.0107342 after"):
        stress_figures.compare(rate_dir, stress_dir)
    assert stress_figures.compare(rate_dir, stress_dir, 0.01)["seeds"] == list(SEEDS)


def test_upto_on_finished_runs_drops_the_later_strains(tmp_path):
    rate_dir, stress_dir = make_dirs(tmp_path)
    result = stress_figures.compare(rate_dir, stress_dir, 0.1)
    np.testing.assert_allclose(result["strain"], RATE_STRAINS[RATE_STRAINS <= 0.1 * 1.001], rtol=1e-9)


def test_the_command_writes_the_csv_and_figure_up_to_upto(tmp_path, capsys):
    upto = 0.01
    rate_dir, stress_dir = make_dirs(tmp_path, done=False, upto=upto)
    out = tmp_path / "check"
    assert stress_figures.main(["--upto", str(upto), rate_dir, stress_dir, str(out)]) == 0
    assert os.path.getsize(out / "stress_control_rate.png") > 0
    with open(out / "stokes_check.csv") as f:
        rows = list(csv.DictReader(f))
    grid = RATE_STRAINS[RATE_STRAINS <= upto * 1.001]
    np.testing.assert_allclose([float(r["strain"]) for r in rows], grid, rtol=1e-5)
    mean_r, se_r = expected(sigma_ss_over_sigma, grid)
    mean_s, se_s = expected(gdot_over_gdot_ss, grid)
    np.testing.assert_allclose([float(r["rate_sigma_ss_over_sigma"]) for r in rows], mean_r, rtol=1e-5)
    np.testing.assert_allclose([float(r["stress_gdot_over_gdot_ss"]) for r in rows], mean_s, rtol=1e-5)
    np.testing.assert_allclose([float(r["z"]) for r in rows],
                               (mean_s - mean_r) / np.hypot(se_r, se_s), rtol=1e-4)
    text = capsys.readouterr().out
    assert f"{len(grid)} logged strains in [0.0001, {upto:g}]" in text
