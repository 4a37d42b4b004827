"""The benchmarks' own arithmetic: parsing LAMMPS's timings, the error measure
and the Pareto front of bench/accuracy.py, on synthetic inputs with known answers."""

import math
import os
import sys

import pytest

BENCH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "bench")
sys.path.insert(0, BENCH)
import accuracy  # noqa: E402
import lcbench  # noqa: E402

OUTPUT = """\
Per MPI rank memory allocation (min/avg/max) = 10.05 | 10.07 | 10.09 Mbytes
Loop time of 0.123 on 1 procs for 100 steps with 200 atoms
Per MPI rank memory allocation (min/avg/max) = 11.5 | 12.25 | 13 Mbytes
Loop time of 4.5 on 2 procs for 2000 steps with 200 atoms
LUBCONTACT_MAXRSS_KB 51234
"""

BREAKDOWN = """Loop time of 0.5 on 1 procs for 100 steps with 1000 atoms
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 0.39       | 0.41       | 0.43       |   0.0 | 81.13
Neigh   | 0.0056     | 0.0056     | 0.0056     |   0.0 |  0.81
Modify  | 0.02       | 0.025      | 0.03       |   0.0 |  5.00
Loop time of 7.0 on 2 procs for 2000 steps with 1000 atoms
Pair    | 5.5        | 5.75       | 6.0        |   1.2 | 82.14
"""


def test_loop_times_in_order():
    assert lcbench.loop_times(OUTPUT) == [0.123, 4.5]


def test_pair_times_are_the_averages_in_order():
    assert lcbench.pair_times(BREAKDOWN) == [0.41, 5.75]
    assert lcbench.pair_times(OUTPUT) == []
    assert lcbench.section_times(BREAKDOWN, "Modify") == [0.025]


def test_memory_is_the_largest_average():
    assert lcbench.memory_mbytes(OUTPUT) == 12.25
    assert math.isnan(lcbench.memory_mbytes("no report"))


def test_peak_rss():
    assert lcbench.max_rss_kbytes(OUTPUT) == 51234.0
    assert math.isnan(lcbench.max_rss_kbytes("Loop time of 1 on 1 procs"))


@pytest.mark.parametrize("metric,value,reference,want", [
    ("eta_r", 11.0, 10.0, 0.1),
    ("eta_r", 9.0, 10.0, 0.1),
    ("min_s", -0.2, -0.25, 0.2),
    ("peak_l_strain", 1e-3, 1e-4, math.log(10.0)),     # strains compare in log
    ("min_s_strain", 0.1, 0.2, math.log(2.0)),
])
def test_relative_error(metric, value, reference, want):
    assert accuracy.relative_error(metric, value, reference) == pytest.approx(want)


def test_pareto_front_keeps_only_unbeaten_runs():
    runs = [dict(name=n, wall_s_per_strain=c, steady_error=e) for n, c, e in
            [("a", 1.0, 0.5), ("b", 2.0, 0.6), ("c", 3.0, 0.2), ("d", 0.5, 0.9), ("e", 4.0, 0.2)]]
    front = accuracy.pareto(runs, "steady_error")
    assert [r["name"] for r in front] == ["d", "a", "c"]


def test_kn_sweep_keeps_the_contact_timestep_fraction():
    assert accuracy.kn_dt(2e4) == pytest.approx(1e-3)
    assert accuracy.kn_dt(2e5) == pytest.approx(1e-3 / math.sqrt(10.0))
    assert accuracy.kn_dt(2e3) == 2e-3      # capped: lubrication at h_min limits it there


def test_every_sweep_contains_its_reference_and_the_base():
    for name, sweep in accuracy.SWEEPS.items():
        if isinstance(sweep["reference"], tuple):    # another sweep's run
            other, value = sweep["reference"]
            assert value in accuracy.SWEEPS[other]["values"], name
            assert accuracy.BASE[other] in sweep["values"], name
        else:
            assert sweep["reference"] in sweep["values"], name
            assert accuracy.BASE[name] in sweep["values"], name


def test_ramp_runs_differ_from_uniform_ones_only_by_the_ramp():
    ramped = accuracy.settings_of("ramp", 0.03)
    uniform = accuracy.settings_of("St", 0.03)
    assert ramped["ramp"] and not uniform["ramp"]
    assert dict(ramped, ramp=False) == uniform
    assert accuracy.key_of(ramped) != accuracy.key_of(uniform)
    assert accuracy.reference_settings("ramp") == accuracy.settings_of("St", 0.0015)


def test_kept_rows_are_those_of_the_sweeps_not_rerun(tmp_path, monkeypatch):
    monkeypatch.setattr(accuracy.lcbench, "RESULTS", str(tmp_path))
    (tmp_path / "accuracy.csv").write_text("# a comment\nsweep,value,failed\ndt,0.001,0\nSt,0.1,0\n"
                                           "level,full,0\n")
    kept = accuracy.kept_rows("accuracy", {"St"}, "sweep")
    assert kept == [dict(sweep="dt", value=0.001, failed=0), dict(sweep="level", value="full", failed=0)]


def test_reversal_report_quotes_the_benchmark_for_its_settings(tmp_path):
    from lubcontact import reversal
    path = tmp_path / "accuracy.csv"
    path.write_text(
        "# comment line\n"
        "sweep,value,failed,is_reference,steady_error,transient_error\n"
        "dt,0.0005,0,1,0,0\n"
        "dt,0.001,0,0,0.001,0.02\n"
        "St,0.01,0,1,0,0\n"
        "St,0.03,0,0,0.002,0.25\n"
        "kn,200000.0,0,1,0,0\n"
        "kn,20000.0,0,0,0.003,0.18\n"
        "level,full,0,1,0,0\n")
    rows = reversal.benchmark_accuracy(dict(dt=0.001), (0.003, 0.0015), str(path))
    # St 0.015 and h_max were not in this benchmark: left out, not invented
    assert rows == [("dt", 0.001, 0.0005, 0.001, 0.02), ("St", 0.03, 0.01, 0.002, 0.25),
                    ("kn", 20000.0, 200000.0, 0.003, 0.18)]
    assert reversal.benchmark_accuracy(dict(dt=0.001), (0.003,), str(tmp_path / "none.csv")) == []



def test_accuracy_metrics_are_the_drivers_measurement():
    # bench/accuracy.py takes its numbers from lubcontact.reversal.measure: on a table of
    # known answers (test_drag_check's), sigma^l over the steady total stress
    from test_drag_check import synthetic
    m = accuracy.metrics(synthetic(3.0 * accuracy.SET["eta"] * 0.003, 2.5, 0.3), 0.003)
    assert m["eta_r"] == pytest.approx(3.0)
    assert m["contact_share"] == pytest.approx(0.5) and m["Zc"] == 1.0
    assert m["early_l"] == pytest.approx(0.1)              # strain 1e-4: before the plateau
    assert m["plateau_l"] == pytest.approx(0.25)           # 2.5 x a tenth over 3e-4..1e-2
    assert m["min_s"] == pytest.approx(0.3, abs=0.01)
    assert m["min_s_strain"] == pytest.approx(0.2, rel=0.2)


MPI_LOG = """  triclinic box = (0.0000000 0.0000000 0.0000000) to (17.9 17.9 17.9) with tilt (0 0 0)
  1 by 1 by 2 MPI processor grid
  ghost atom cutoff = 1.35
Loop time of 0.1 on 2 procs for 10 steps with 5000 atoms
MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 0.5        | 0.6        | 0.7        |   0.0 | 60.00
Comm    | 0.1        | 0.2        | 0.3        |   0.0 | 20.00
Loop time of 2.0 on 2 procs for 200 steps with 5000 atoms
MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 1.1        | 1.2        | 1.3        |   0.0 | 60.00
Neigh   | 0.01       | 0.02       | 0.03       |   0.0 |  1.00
Comm    | 0.3        | 0.4        | 0.5        |   0.0 | 20.00
Output  | 0.001      | 0.002      | 0.003      |   0.0 |  0.10
Modify  | 0.2        | 0.3        | 0.4        |   0.0 | 15.00
Other   |            | 0.078      |            |       |  3.90

Nlocal:        2500.00 ave        2600 max        2400 min
"""


def test_mpi_breakdown_is_the_last_runs_avg_column():
    import mpi
    got = mpi.breakdown(MPI_LOG)
    assert (got["loop"], got["ranks"], got["steps"]) == (2.0, 2, 200)
    assert {k: got[k] for k in mpi.SECTIONS} == dict(Pair=1.2, Neigh=0.02, Comm=0.4,
                                                      Output=0.002, Modify=0.3, Other=0.078)
    assert (got["ghost_cutoff"], got["box_length"], got["grid"]) == (1.35, 17.9, "1x1x2")
    with pytest.raises(lcbench.RunFailed):
        mpi.breakdown("Loop time of 1 on 1 procs for 1 steps with 1 atoms\n")


def test_mpi_grid_and_exchange_area():
    import mpi
    assert mpi.grid(8) == (2, 2, 2) and sorted(mpi.grid(2)) == [1, 1, 2]
    assert sorted(mpi.grid(4)) == [1, 2, 2] and sorted(mpi.grid(12)) == [2, 2, 3]
    assert mpi.exchange_area((1, 1, 1), 10.0) == 0
    assert mpi.exchange_area((1, 2, 1), 10.0) == pytest.approx(200.0)    # two faces of 10 x 10
    assert mpi.exchange_area((4, 4, 4), 8.0) == pytest.approx(6 * 2.0 ** 2)  # cubes of side 2


def test_mpi_projection_from_a_known_split():
    import mpi
    N, L = 8000, 40.0
    # one rank: 100 us compute + 4 us own ghost copies; two ranks (a slab, two faces of
    # L^2 = 3200 swapped across): Comm 320 us, so 0.1 us per unit area
    rows = [dict(N=N, ranks=1, us_per_step=104.0, comm_us_per_step=4.0, box_length=L,
                 ghost_cutoff=1.0, parallel_efficiency=1.0, grid="1x1x1"),
            dict(N=N, ranks=2, us_per_step=400.0, comm_us_per_step=320.0, box_length=L,
                 ghost_cutoff=1.0, parallel_efficiency=0.13, grid="1x1x2")]
    proj = {r["ranks"]: r for r in mpi.projection(rows, 0.05, counts=(1, 2, 8, 64, 4096))}
    assert proj[1]["us_per_step"] == pytest.approx(104.0) and proj[1]["efficiency"] == 1.0
    assert proj[2]["us_per_step"] == pytest.approx(50.0 + 320.0)
    assert proj[8]["compute_us"] == pytest.approx(100.0 / 8)
    assert proj[8]["comm_us"] == pytest.approx(0.1 * 6 * 20.0 ** 2)       # cubes of side 20
    assert proj[8]["efficiency"] == pytest.approx(104.0 / (8 * 252.5))
    assert proj[64]["comm_us"] == pytest.approx(0.1 * 6 * 10.0 ** 2)
    assert proj[64]["comm_us"] / proj[8]["comm_us"] == pytest.approx((1 / 8) ** (2 / 3))
    assert proj[8]["subdomain_side"] == pytest.approx(20.0) and proj[4096]["in_range"] == 0
    # efficiencies 1, 0.14, 0.051, 0.026: the most ranks at >= 0.05 are 8
    assert [P for P, r in proj.items() if r["recommended"]] == [8]
    none = mpi.projection(rows, 2.0, counts=(1, 2, 8))
    assert [r["ranks"] for r in none if r["recommended"]] == [1]


def test_report_does_not_quote_a_smoke_test(tmp_path, monkeypatch):
    import report
    monkeypatch.setattr(report, "RESULTS", str(tmp_path))
    assert "Not measured yet" in report.mpi()[0] and "does not exist" in report.mpi()[0]
    lines = ["N,ranks,oversubscribed,us_per_step,us_per_step_min,us_per_step_max,speedup,"
             "parallel_efficiency," + ",".join(f"{s}_us_per_step" for s in
                                              ("pair", "neigh", "comm", "modify", "output",
                                               "other")),
             "5000,4,1,300,290,310,1.2,0.3,200,5,60,30,1,4"]
    (tmp_path / "mpi.csv").write_text("# bench/mpi.py --quick\n# SMOKE TEST (--quick), not a "
                                      "measurement; x\n" + "\n".join(lines) + "\n")
    assert "smoke test" in report.mpi()[0]
    (tmp_path / "mpi.csv").write_text("# bench/mpi.py\n" + "\n".join(lines) + "\n")
    table = "\n".join(report.mpi())
    assert "| 5000 | 4 (oversubscribed: 2 cores) | 300 (290 – 310) |" in table

def flow_run(set_name, gdot, seed, sigma_r, gdot_s, late=None):
    row = dict(set=set_name, gdot_r=gdot, seed=seed, sigma_r=sigma_r, eta_r=sigma_r / gdot,
               gdot_s=gdot_s, sigma_s=sigma_r, eta_s=sigma_r / gdot_s,
               eta_s_over_eta_r=gdot / gdot_s, strain_w_r=0.3, strain_w_s=0.3 * gdot_s / gdot)
    if late is not None:
        row["eta_r_late"] = late
    return row


def test_stress_flow_curve_takes_the_ratio_of_the_means():
    import stress_flow_curve
    gdot = 0.01
    sigma = [0.03, 0.02, 0.04]
    rates = [0.012, 0.006, 0.009]
    late = [3.0, 2.0, 4.5]
    runs = [flow_run("rep", gdot, k + 1, s, g, e) for k, (s, g, e) in enumerate(zip(sigma, rates, late))]
    row = stress_flow_curve.summarise(runs)[0]
    mean_rate = sum(rates) / 3
    assert row["eta_r"] == pytest.approx(sum(sigma) / 3 / gdot)
    assert row["eta_s"] == pytest.approx(sum(sigma) / 3 / mean_rate)
    assert row["eta_s_over_eta_r"] == pytest.approx(gdot / mean_rate)
    # the old estimator, kept for comparison: larger (Jensen), here 1.2037 against 1.1111
    assert row["eta_s_over_eta_r_mean_of_ratios"] == pytest.approx(sum(gdot / g for g in rates) / 3)
    assert row["eta_s_over_eta_r_mean_of_ratios"] > row["eta_s_over_eta_r"]
    # jackknife: the leave-one-out estimates gdot / mean of the other two rates
    loo = [gdot / ((sum(rates) - g) / 2) for g in rates]
    m = sum(loo) / 3
    assert row["eta_s_over_eta_r_se"] == pytest.approx(math.sqrt(2 / 3 * sum((v - m) ** 2 for v in loo)))
    assert row["eta_s_over_eta_r_late"] == pytest.approx(sum(sigma) / sum(rates) / (sum(late) / 3))
    assert row["eta_r_late_over_eta_r"] == pytest.approx(sum(late) / 3 / (sum(sigma) / 3 / gdot))


def test_the_jackknife_of_a_mean_is_its_standard_error():
    import numpy as np
    import stress_flow_curve
    values = np.array([1.0, 2.5, 0.5, 4.0])
    se = np.std(values, ddof=1) / 2
    assert stress_flow_curve.jackknife_se(values, np.mean) == pytest.approx(se)


def series_case(tmp_path, seed, rate_of_row, stress_of_row, sigma_r, rows=300):
    """Series and logs of bench/stress_flow_series.py's runs for one seed."""
    import stress_flow_series
    for control, column in (("stress", rate_of_row), ("rate", stress_of_row)):
        path = stress_flow_series.series_path(series_args(tmp_path), "rep", 0.1, seed, control)
        with open(path, "w") as f:
            f.write("# Time-averaged data for fix ts\n# TimeStep v\n")
            for k in range(rows):
                f.write(f"{1000 + k + 1} {column(k)} {sigma_r}\n")
        with open(path[:-len(".series")] + ".in.log", "w") as f:
            f.write(f"start: sigma_r {sigma_r}\nTotal wall time: 0:00:01\n")


def series_args(tmp_path):
    import argparse
    # develop 0.01 and average 0.003 at gdot 0.1, dt 0.001: windows of 30 steps, the
    # bench's (j = 0) from step 100 after the switch
    return argparse.Namespace(workdir=str(tmp_path), dt=0.001, develop=0.01, average=0.003,
                              sets=["rep"], rates=[0.1], seeds=[1, 2], out=str(tmp_path / "out"))


def test_stress_flow_series_places_and_weighs_the_windows_as_the_bench(tmp_path):
    import numpy as np
    import stress_flow_series
    # seed 1: rate 0.08 and 0.12 by turns, but 0.2 over the bench's window (steps 100
    # to 129); seed 2: 0.05 throughout. Rate control's stress 0.3, 0.31 by turns.
    series_case(tmp_path, 1, lambda k: 0.2 if 100 <= k < 130 else (0.08 if k % 2 else 0.12),
                lambda k: 0.3 + 0.01 * (k % 2), 0.33)
    series_case(tmp_path, 2, lambda k: 0.05, lambda k: 0.3, 0.2)
    args = series_args(tmp_path)
    w = stress_flow_series.windows(args, "rep", 0.1, 1)
    stress = {x["j"]: x for x in w if x["control"] == "stress"}
    assert sorted(stress) == list(range(-3, 6))
    assert stress[0]["gdot_t"] == pytest.approx(0.2)
    assert stress[1]["gdot_t"] == pytest.approx(0.1)
    assert stress[1]["eta"] == pytest.approx(0.33 / 0.1)
    assert stress[1]["gdot_strain_weighted"] == pytest.approx((0.08 ** 2 + 0.12 ** 2) / 2 / 0.1)
    assert stress[1]["eta_mean_in_time"] == pytest.approx(0.33 * (1 / 0.08 + 1 / 0.12) / 2)
    rate = {x["j"]: x for x in w if x["control"] == "rate"}
    assert rate[0]["eta"] == pytest.approx(0.305 / 0.1)
    per_seed = {s: stress_flow_series.windows(args, "rep", 0.1, s) for s in (1, 2)}
    row = stress_flow_series.terms("rep", 0.1, per_seed, args)
    x = np.array([0.2, 0.05]) / 0.1
    assert row["bench_mean_of_ratios"] == pytest.approx(np.mean(1 / x))
    assert row["ratio_of_means"] == pytest.approx(1 / np.mean(x))
    assert row["jensen_cv2"] == pytest.approx(np.var(x, ddof=1) / np.mean(x) ** 2)
    # long run: seed 1's windows j = 0..5 have mean rate (0.2 + 5 * 0.1) / 6
    eta_s = [0.33 / ((0.2 + 5 * 0.1) / 6), 0.2 / 0.05]
    assert row["eta_s_long"] == pytest.approx(np.mean(eta_s))
    assert row["long_ratio_of_means"] == pytest.approx(np.mean(eta_s) / np.mean([3.05, 3.0]))


def test_quick_preshear_windows_and_holm_per_quantity():
    import numpy as np
    import quick_preshear as qp
    # Holm within each quantity: p 0.001, 0.02, 0.04 of three windows: 0.001 <= 0.05/3
    # rejects, 0.02 <= 0.05/2 rejects, 0.04 <= 0.05 rejects; 0.03 as the smallest of
    # another quantity's three does not (above 0.05/3)
    rows = [dict(quantity="eta/eta_f", p=p) for p in (0.04, 0.001, 0.02)] + \
        [dict(quantity="Z_c", p=p) for p in (0.03, 0.5, 0.9)]
    qp.holm(rows)
    assert [r["different"] for r in rows] == [True, True, True, False, False, False]
    # a pre-shear whose stress is 2 up to strain 1 and 1 after, with noise: the early
    # window differs from the late plateau, a window inside the plateau does not
    strain = np.arange(0.1, 2.01, 0.1)
    runs = {}
    for seed in range(1, 7):
        noise = np.random.default_rng(seed).normal(0.0, 0.05, len(strain))
        s = np.where(strain <= 1.0 + 1e-9, 2.0, 1.0) + noise
        runs[seed] = dict(phase=np.ones_like(strain), strain=strain, s=s, s_c=0.8 * s,
                          Zc=2.5 + noise, s_lo=s, s_lc=s, A_xy=-0.03 + noise)
    out = qp.compare(runs, (1.0, 2.0), [(0.0, 1.0), (1.0, 1.5)])
    eta = {r["lo"]: r for r in out if r["quantity"] == "eta/eta_f"}
    assert eta[0.0]["diff"] == pytest.approx(1.0 / (qp.ETA_F * qp.GDOT), rel=0.05)
    assert eta[0.0]["different"] and not eta[1.0]["different"]
    assert eta[1.0]["p"] > 0.05 and abs(eta[1.0]["diff"]) < 3 * eta[1.0]["diff_se"]
    with pytest.raises(ValueError, match="no pre-shear points"):
        qp.steady_values(runs[1], 3.0, 3.5)
