"""The reversal driver as a package: its helpers, its criteria table, and that it installs."""

import os

import pytest

import lubcontact
from lubcontact.reversal import protocol


def test_stokes_number_of_the_decks_units_and_its_inverse():
    # St = rho gdot d^2 / eta_f with rho 1, d 1, eta_f 0.1
    assert protocol.stokes_number(0.003) == 0.03
    assert protocol.stokes_number(0.01, density=2.0, diameter=0.5, viscosity=0.05) == \
        pytest.approx(0.1)
    for st in (0.1, 0.03, 0.0015):
        assert protocol.shear_rate(st) == pytest.approx(st / 10.0, rel=1e-15)
        assert protocol.stokes_number(protocol.shear_rate(st)) == pytest.approx(st, rel=1e-15)


def test_parameter_sets_are_read_from_the_parameter_file(tmp_path):
    base = protocol.parameter_set("base")
    assert base == dict(eta=0.1, h_min=0.001, h_max=0.05, k_n=20000.0, k_t=5714.285714,
                        mu_p=0.2, k_rep=0.0)
    assert protocol.parameter_sets()["rep_1e-6"]["k_rep"] == 1e-6
    assert protocol.ETA_F == base["eta"]
    path = tmp_path / "p.lubcontact"
    path.write_text("# name eta ...\nthick 0.3 0.001 0.05 2e4 5e3 0.2 0  # a comment\n")
    assert protocol.parameter_set("thick", str(path))["eta"] == 0.3


def test_launcher_path_follows_the_build_folder(tmp_path, monkeypatch):
    exe = tmp_path / "lmp_lubcontact"
    exe.write_text("")
    (tmp_path / "lubcontact-paths.txt").write_text(f"library=/x/lib.so\nlauncher={exe}\n")
    monkeypatch.setenv("LUBCONTACT_BUILD_DIR", str(tmp_path))
    assert lubcontact.launcher_path() == str(exe)


def test_every_criterion_cites_the_physics_page_and_reports_use_its_wording():
    from lubcontact.reversal import criteria
    from conftest import REPO
    with open(os.path.join(REPO, "docs", "physics.rst")) as f:
        page = f.read().splitlines()
    sections = {title for title, rule in zip(page, page[1:])
                if title and set(rule) == {"-"} and len(rule) == len(title)}
    for name, c in criteria.CRITERIA.items():
        assert c.notes.split(":")[0].split(",")[0] in sections, name
        assert c.shape and isinstance(c.limits, dict), name
        for key, paper in c.paper.items():          # a value the paper states, and how precisely
            assert paper.precision > (1 if paper.log else 0), (name, key)
    # a sweep reports its shapes in the table's wording
    ms = {k: dict(s_l_peak_strain=1e-3, s_l_peak=p, s_l_steady=1.0, s_bar=1.0, h_steady=0.06,
                  h_end_rest=h) for k, p, h in (("full rest", 1.0, 0.08), ("rest 0.01", 2.0, 0.06))}
    assert [shape for shape, *_ in criteria.sweep_shapes("3", ms)] == \
        [criteria.CRITERIA[n].shape for n in ("full_rest_h_grows", "full_rest_no_surge",
                                             "short_rest_surge")]


def test_every_figure1_criterion_says_where_the_fidelity_page_explains_a_no():
    from lubcontact.reversal import criteria, report
    from conftest import REPO
    with open(os.path.join(REPO, "docs", "fidelity.md")) as f:
        headings = {line.lstrip("#").strip() for line in f if line.startswith("## ")}
    figure1 = {k for k, c in criteria.CRITERIA.items() if c.figure == "1"}
    assert set(report.FIDELITY_WHY) == figure1
    for name, (heading, sentence) in report.FIDELITY_WHY.items():
        assert heading in headings, name
        assert sentence.endswith(".") and ". " not in sentence, name
    assert report.anchor("1. The paper's statements, one row each") == \
        "1-the-papers-statements-one-row-each"


def test_the_decks_are_package_data_with_the_repositorys_layout(tmp_path, monkeypatch):
    from conftest import EXAMPLES
    from lubcontact.reversal import runner
    deck = runner.deck_dir()
    for name in ("in.reversal", "in.cost", "point.lmp", "rate.lmp", "snapshot.lmp",
                 "model_lubcontact.lmp", "model_stock.lmp"):
        with open(os.path.join(deck, name)) as f, open(os.path.join(EXAMPLES, "reversal", name)) as g:
            assert f.read() == g.read(), name
    # the decks' own relative paths
    assert os.path.exists(os.path.join(deck, "..", "packing", "in.packing"))
    assert os.path.exists(os.path.join(deck, "..", "..", "potentials", "ness_sun.lubcontact"))
    monkeypatch.setattr(runner, "DECK_DIR", str(tmp_path))
    with pytest.raises(FileNotFoundError, match="package data"):
        runner.deck_dir()


def test_pip_installs_the_driver_with_its_decks(tmp_path):
    """pip (Debian's, no index, no build isolation) installs the package from a copy
    of the repository into a --target folder, whose module and console script then
    run without the repository's python/ on the path."""
    import shutil
    import subprocess
    import sys
    from conftest import REPO
    source, target = tmp_path / "source", tmp_path / "site"
    def ignore(folder, names):
        skip = {".git", "__pycache__", "accuracy-runs"}
        if os.path.samefile(folder, REPO):      # the builds and the results of runs
            skip |= {n for n in names if n.startswith("build") or n == "results"}
        return skip & set(names)

    shutil.copytree(REPO, source, symlinks=True, ignore=ignore)
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-deps",
                    "--no-index", "--no-cache-dir", "--disable-pip-version-check", "--quiet",
                    "--target", str(target), str(source)], check=True)
    # the repository's python/ off the path; the rest (another LAMMPS's module) kept
    ours = os.path.realpath(os.path.join(REPO, "python"))
    kept = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep)
            if p and os.path.realpath(p) != ours]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(target)] + kept))
    where = subprocess.run(
        [sys.executable, "-c", "import lubcontact.reversal.runner as r; print(r.deck_dir())"],
        cwd=tmp_path, env=env, check=True, capture_output=True, text=True).stdout.strip()
    assert where.startswith(str(target))
    for name in ("in.reversal", "in.cost", "../packing/in.packing",
                 "../../potentials/ness_sun.lubcontact", "../../accuracy.csv"):
        path = os.path.join(where, name)
        assert os.path.isfile(path) and not os.path.islink(path), name
    for command in ([sys.executable, "-m", "lubcontact.reversal", "--help"],
                    [str(target / "bin" / "lubcontact-reversal"), "--help"]):
        out = subprocess.run(command, cwd=tmp_path, env=env, check=True, capture_output=True,
                             text=True).stdout
        for word in ("--figure", "--scale", "--out", "--cost-file", "fidelity", "convergence",
                     "compare", "drag-check", "phi-scan"):
            assert word in out, (command, word)
