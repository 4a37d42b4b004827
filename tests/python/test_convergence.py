"""The Stokes-number convergence tool on synthetic ensembles (no LAMMPS)."""

import os
import re

import numpy as np
import pytest

from lubcontact.reversal import convergence, measure
from test_reversal import synthetic_reversal


def write_ensemble(folder, transient=0.0, zc_scale=1.0, contacts=(0.55, 0.65)):
    """Realisations r<seed>.dat of the synthetic reversal: a sigma^l transient of
    height `transient` right after reversal, Z_c scaled by zc_scale."""
    os.makedirs(folder)
    for seed, contact in enumerate(contacts, start=1):
        table, post, _, _, (n1, n2, _) = synthetic_reversal(contact)
        table["s_l"][n1 + n2:] += transient * np.exp(-post / 1e-5)
        table["Zc"] = table["Zc"] * zc_scale
        names = list(table)
        rows = np.column_stack([table[n] for n in names])
        np.savetxt(os.path.join(folder, f"r{seed}.dat"), rows, header=" ".join(names))
    return str(folder)


def test_convergence_table_and_figure(tmp_path, capsys):
    fast = write_ensemble(tmp_path / "fast", transient=1.0, zc_scale=1.2)
    slow = write_ensemble(tmp_path / "slow", transient=0.02, zc_scale=1.2)
    limit = write_ensemble(tmp_path / "limit")
    prefix = str(tmp_path / "conv")
    assert convergence.main(["--out", prefix, "--case", f"St 1e-2={fast}",
                             "--case", f"St 5e-3={slow}", "--limit", f"Stokes limit={limit}"]) == 0
    assert os.path.getsize(prefix + ".png") > 0
    rows = {line.split(" | ")[0].lstrip("| "): line.split(" | ")
            for line in open(prefix + ".md").read().splitlines() if line.startswith("| ")}
    # sigma^l at 1e-5 (steady 0.4): 1 + e^-1 / 0.4 x steady at St 1e-2, within 5 % at 5e-3
    sl5 = rows["sigma^l(1e-5) / steady sigma^l"]
    assert sl5[-1] == "0.005 |"
    assert sl5[1].startswith(f"{1 + np.exp(-1) / 0.4:.3g} ± 0 (+")
    # the same at every St: the largest St given; Z_c 20 % off everywhere, without noise
    assert rows["steady sigma^c / sigma"][-1] == "0.01 |"
    assert "(+0.0%, inside 2 SE)" in rows["steady sigma^c / sigma"][1]
    assert rows["steady Z_c"][-1] == "not within 5% |"
    assert rows["steady Z_c"][1] == "1.8 ± 0 (+20.0%)"
    # the limit's label names no St and its folder no rate: sigma_bar, not eta
    assert "steady sigma" in rows and "steady eta / eta_f" not in rows
    assert "steady spin" not in rows                    # no spin column in these tables
    assert "Stokes-number convergence" in capsys.readouterr().out


def test_differences_and_the_largest_st_within_tolerance():
    est = measure.Estimate
    limit = {"x": est(1.0, 0.01, 4), "g": est(-2.0, 0.05, 4, log=True)}
    cases = {0.01: {"x": est(1.10, 0.02, 4), "g": est(-1.9, 0.05, 4, log=True)},
             0.005: {"x": est(1.04, 0.02, 4), "g": est(-1.99, 0.05, 4, log=True)}}
    relative, inside = convergence.difference(cases[0.01]["x"], limit["x"])
    assert relative == pytest.approx(0.10) and not inside          # 0.1 > 2 sqrt(0.01² + 0.02²)
    assert convergence.difference(cases[0.005]["x"], limit["x"])[1]
    assert convergence.difference(cases[0.01]["g"], limit["g"])[0] == pytest.approx(10 ** 0.1 - 1)
    assert convergence.largest_within("x", cases, limit) == 0.005
    assert convergence.largest_within("g", cases, limit) == 0.005
    cases[0.005]["x"] = est(1.2, 0.02, 4)
    assert convergence.largest_within("x", cases, limit) is None


def test_labels_and_rates():
    assert convergence.stokes_of("St 5e-3") == 5e-3
    with pytest.raises(ValueError, match="names no Stokes number"):
        convergence.stokes_of("Stokes limit")
    assert convergence.rate_of("/x/gdot_0.0005/") == 0.0005
    assert convergence.rate_of("/x/run", "St 1e-2") == pytest.approx(1e-3)
    assert convergence.rate_of("/x/run", "limit") is None


def deck_columns():
    """The column names of in.reversal's output, from its header line."""
    deck = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "reversal",
                        "in.reversal")
    header = next(line for line in open(deck) if line.startswith('print "# phase'))
    return header.split('"')[1].lstrip("# ").split()


def driver_ensembles(out, contacts=(0.55, 0.65)):
    """The quick scale's two rates as the deck writes them, for the driver's --no-run."""
    for rate, transient in (("0.003", 1.0), ("0.0015", 0.5)):
        folder = write_ensemble(out / f"gdot_{rate}", transient=transient, contacts=contacts)
        for name in os.listdir(folder):    # the columns the figures draw, as the deck writes
            path = os.path.join(folder, name)
            with open(path) as f:
                names = f.readline().lstrip("# ").split()
            data = np.loadtxt(path, ndmin=2)
            table = {n: data[:, k] for k, n in enumerate(names)}
            full = [table.get(n, np.zeros(len(data))) for n in deck_columns()]
            np.savetxt(path, np.column_stack(full), header=" ".join(deck_columns()))


def test_the_driver_report_holds_the_st_convergence_of_its_rates(tmp_path):
    from lubcontact.reversal import cli
    out = tmp_path / "run"
    driver_ensembles(out)
    assert cli.main(["--no-run", "--scale", "quick", "--realisations", "2",
                     "--out", str(out)]) == 0
    text = (out / "report.md").read_text()
    from lubcontact.reversal import SCALES
    assert f"a pre-shear of {SCALES['quick']['pre_strain']:g} instead of 6, " in text
    assert "## Stokes-number convergence" in text
    assert "| quantity | St 0.03 (2) | St 0.015 (the lowest run) | largest St within 5% |" in text
    assert (out / "convergence.png").stat().st_size > 0


def test_each_no_row_of_the_driver_report_links_to_the_fidelity_pages_explanation(tmp_path):
    # a contact share far above the paper's 0.6: that row says no, others yes
    from conftest import REPO
    from lubcontact.reversal import cli
    out = tmp_path / "run"
    driver_ensembles(out, contacts=(0.85, 0.9))
    assert cli.main(["--no-run", "--scale", "quick", "--realisations", "2",
                     "--out", str(out)]) == 0
    page = os.path.join(REPO, "docs", "fidelity.md")
    with open(page) as f:       # the page's section anchors, as GitHub makes them
        anchors = {re.sub(r"[^\w\- ]", "", line.lstrip("#").strip().lower()).replace(" ", "-")
                   for line in f if line.startswith("#")}
    lines = (out / "report.md").read_text().splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("| shape"))
    rows = [[cell.strip() for cell in line.strip()[1:-1].split("|")]
            for line in lines[start:] if line.startswith("|")]
    rows = rows[:next((k for k, r in enumerate(rows) if len(r) != 5), len(rows))]
    assert rows[0][-1] == "why not (docs/fidelity.md)" and len(rows) > 10
    shown = {row[0]: row[3] for row in rows[2:]}
    assert shown[next(r[0] for r in rows if r[0].startswith("steady: contact share"))] == "no"
    assert "yes" in shown.values()
    for shape, measured, paper, verdict, why in rows[2:]:
        if verdict == "yes":
            assert why == "", shape
            continue
        found = re.fullmatch(r"([^\[\]]+) \(\[fidelity\.md, section (\d)\]\(([^)#]+)#([\w-]+)\)\)\.",
                             why)
        assert found, (shape, why)
        sentence, section, target, anchor = found.groups()
        assert ". " not in sentence and len(sentence) > 40, shape        # one sentence
        assert os.path.samefile(os.path.join(out, target), page), shape
        assert anchor in anchors and anchor.startswith(section + "-"), (shape, anchor)
