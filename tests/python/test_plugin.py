"""The package as a LAMMPS plugin: 'plugin load' in the stock lmp of the
LAMMPS the package was built against, and in a plain Python instance.

Needs a LAMMPS with the PLUGIN package (4Feb2025 built by
tools/build-lammps-2025); Debian's 29Sep2021 has none, so there these tests
are skipped."""

import os
import subprocess

import pytest

from conftest import EXAMPLES, QUIET, build_paths, subprocess_env
import lubcontact


def stock_lmp():
    lmp = build_paths().get("lmp", "")
    if not lmp or lmp.endswith("NOTFOUND") or not os.path.exists(lmp):
        pytest.skip("no lmp of the LAMMPS built against (LAMMPS_EXECUTABLE)")
    help_text = subprocess.run([lmp, "-h"], env=subprocess_env(), capture_output=True,
                               text=True).stdout
    installed = help_text.split("Installed packages:")[-1].split("List of individual")[0]
    if "PLUGIN" not in installed.split():
        pytest.skip(f"{lmp} has no PLUGIN package")
    return lmp


def run_with_plugin(lmp, tmp_path, nprocs=1):
    deck = tmp_path / "in.plugin"
    deck.write_text(f"plugin load {lubcontact.library_path()}\n"
                    "plugin list\n"
                    f"include {os.path.join(EXAMPLES, 'shear', 'in.shear')}\n")
    cmd = [lmp, "-nocite", "-in", str(deck), "-log", "none", "-var", "strain", "0.002",
           "-var", "drag_scale", "1"]
    if nprocs > 1:
        cmd = ["mpirun", "-np", str(nprocs)] + cmd
    return subprocess.run(cmd, cwd=os.path.join(EXAMPLES, "shear"), env=subprocess_env(),
                          capture_output=True, text=True, timeout=300)


def test_stock_lmp_does_not_know_the_styles_without_the_plugin(tmp_path):
    lmp = stock_lmp()
    deck = tmp_path / "in.noplugin"
    deck.write_text("units lj\natom_style sphere\nregion b block 0 5 0 5 0 5\ncreate_box 1 b\n"
                    "pair_style lubcontact\n")
    proc = subprocess.run([lmp, "-nocite", "-in", str(deck), "-log", "none"],
                          env=subprocess_env(), capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0
    assert "Unrecognized pair style 'lubcontact'" in proc.stdout + proc.stderr


@pytest.mark.parametrize("nprocs", [1, 2])
def test_plugin_load_in_stock_lmp_runs_the_shear_example(tmp_path, nprocs):
    proc = run_with_plugin(stock_lmp(), tmp_path, nprocs)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    assert "Loading plugin: LubContact pair style lubcontact" in out
    assert "compute style plugin lubcontact/stress" in out
    assert "compute style plugin lubcontact/micro" in out
    assert "fix style plugin lubcontact/drag" in out
    assert "fix style plugin lubcontact/shear_stress" in out
    assert f"on {nprocs} procs for 200 steps with 200 atoms" in out
    assert "pair lubcontact: estimated largest stable timestep" in out


def test_plugin_load_in_a_plain_python_instance():
    stock_lmp()    # skips without PLUGIN
    from lammps import lammps
    plain = lammps(cmdargs=list(QUIET))
    assert plain.has_package("PLUGIN")
    assert not plain.has_style("pair", "lubcontact")
    plain.command(f"plugin load {lubcontact.library_path()}")
    assert plain.has_style("pair", "lubcontact")
    assert plain.has_style("compute", "lubcontact/stress")
    assert plain.has_style("compute", "lubcontact/micro")
    assert plain.has_style("fix", "lubcontact/drag")
    assert plain.has_style("fix", "lubcontact/shear_stress")
    os.chdir(os.path.join(EXAMPLES, "shear"))
    plain.command("variable strain index 0.002")
    plain.file("in.shear")
    assert plain.get_natoms() == 200
    assert plain.extract_variable("shear_stress") > 0.0
    plain.close()
