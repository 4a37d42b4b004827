"""The fidelity study's runner and tables on synthetic ensembles (no LAMMPS)."""

import os

import pytest

from lubcontact.reversal import fidelity
from test_convergence import write_ensemble


def study_folder(out, name, finished=(1, 2), **changes):
    """out/<name>/gdot_0.001 with the synthetic realisations, those of `finished`
    with a log that says they ran to their end."""
    folder = write_ensemble(os.path.join(out, name, "gdot_0.001"), **changes)
    for seed in finished:
        with open(os.path.join(folder, f"log.r{seed}"), "w") as f:
            f.write("reversal: done, output in r.dat\n")
    return folder


def rows_of(path):
    """{first cell: [cells]} of the markdown tables in path."""
    rows = {}
    for line in open(path).read().splitlines():
        if line.startswith("| ") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            rows.setdefault(cells[0], []).append(cells)
    return rows


def test_tables_mark_what_differs_from_default(tmp_path):
    out = str(tmp_path)
    study_folder(out, "default")
    study_folder(out, "legacy", zc_scale=1.2)
    study_folder(out, "centre", finished=(1,))      # realisation 2 did not finish
    assert fidelity.main(["--no-run", "--out", out]) == 0
    rows = rows_of(os.path.join(out, "fidelity.md"))
    header = rows["variant"][0]
    zc = header.index("Z_c")
    share = header.index("sigma^c / sigma")
    default = rows[fidelity.BY_NAME["default"].label][0]
    legacy = rows[fidelity.BY_NAME["legacy"].label][0]
    centre = rows[fidelity.BY_NAME["centre"].label][0]
    assert default[1] == legacy[1] == "2" and centre[1] == "1"
    # Z_c 20 % up without noise: bold; the contact share is the same: not bold
    assert legacy[zc].startswith("**") and not default[zc].startswith("**")
    assert float(legacy[zc].strip("*").split()[0]) == pytest.approx(float(default[zc].split()[0]) * 1.2)
    assert not legacy[share].startswith("**")
    assert rows["paper"][0][share] == "0.6 ± 0.1"     # report.CRITERIA's
    assert os.path.getsize(os.path.join(out, "fidelity_legacy.png")) > 0


def test_driver_command_puts_the_variant_after_the_base():
    variant = fidelity.BY_NAME["n2000"]
    words = fidelity.driver_command(variant, "OUT", 2)
    assert words[1:3] == ["-m", "lubcontact.reversal"]
    base_end = 3 + len(fidelity.BASE)
    assert words[3:base_end] == fidelity.BASE
    assert words[base_end:base_end + len(variant.args)] == variant.args
    assert words[-5:] == ["--jobs", "2", "--resume", "--out", os.path.join("OUT", "n2000")]
    # every variant's name is unique and its folder a plain name
    names = [v.name for v in fidelity.VARIANTS]
    assert len(set(names)) == len(names) and all(os.sep not in n for n in names)
    assert all(n in fidelity.BY_NAME for names in fidelity.FIGURES.values() for n in names)
