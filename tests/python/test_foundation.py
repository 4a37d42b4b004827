"""The package builds, registers into LAMMPS and runs decks from every entry point."""

import ctypes
import os
import subprocess

import pytest

from conftest import EXAMPLES, QUIET, REPO, new_lammps, subprocess_env
import lubcontact


def launcher():
    build = os.environ.get("LUBCONTACT_BUILD_DIR", os.path.join(REPO, "build"))
    with open(os.path.join(build, "lubcontact-paths.txt")) as f:
        return dict(line.strip().split("=", 1) for line in f)["launcher"]


def test_python_instance_has_the_styles(lmp):
    assert lmp.has_style("pair", "lubcontact")
    assert "pair lubcontact" in lubcontact.styles()


def test_plain_lammps_instance_does_not_have_them():
    from lammps import lammps
    plain = lammps(cmdargs=list(QUIET))
    assert not plain.has_style("pair", "lubcontact")
    plain.close()


def test_python_instance_runs_the_shear_example():
    lmp = new_lammps(extra=["-var", "strain", "0.002"])
    os.chdir(os.path.join(EXAMPLES, "shear"))
    lmp.file("in.shear")
    assert lmp.get_natoms() == 200
    assert lmp.extract_global("ntimestep") > 15000
    # sheared suspension: positive shear stress (minus LAMMPS's pxy)
    assert lmp.extract_variable("shear_stress") > 0.0
    lmp.close()


def test_launcher_help_lists_package_styles():
    out = subprocess.run([launcher(), "-h"], env=subprocess_env(), capture_output=True, text=True,
                         check=True).stdout
    assert "LubContact styles: pair lubcontact" in out
    assert "fix lubcontact/drag" in out
    assert "fix lubcontact/shear_stress" in out
    pair_section = out[out.index("Pair styles:"):]
    assert "lubcontact" in pair_section.split("Bond styles:")[0]
    assert "lubricate/poly" in pair_section    # the stock styles are listed too


def test_launcher_runs_deck_on_two_ranks(tmp_path):
    out = subprocess.run(["mpirun", "-np", "2", launcher(), "-in", "in.shear", "-log", "none",
                          "-var", "strain", "0.002"],
                         cwd=os.path.join(EXAMPLES, "shear"), env=subprocess_env(),
                         capture_output=True, text=True, check=True).stdout
    assert "on 2 procs for 200 steps with 200 atoms" in out


def test_plugin_entry_point_is_exported():
    lib = ctypes.CDLL(lubcontact.library_path())
    assert hasattr(lib, "lammpsplugin_init")
    assert hasattr(lib, "lubcontact_register")


@pytest.mark.mpi
def test_python_instance_under_mpi():
    from mpi4py import MPI
    comm = MPI.COMM_WORLD
    lmp = new_lammps(comm=comm, extra=["-var", "strain", "0.002"])
    os.chdir(os.path.join(EXAMPLES, "shear"))
    lmp.file("in.shear")
    nlocal = lmp.extract_setting("nlocal")
    assert comm.allreduce(nlocal) == 200
    assert lmp.extract_setting("world_size") == 2
    assert 0 < nlocal < 200     # the atoms really are split between the ranks
    lmp.close()
