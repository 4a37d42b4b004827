"""The analysis modules and the driver import without LAMMPS's Python module: only
lubcontact.lammps() needs it (the driver runs lmp_lubcontact)."""

import os
import subprocess
import sys

from conftest import REPO

MODULES = ["lubcontact", "lubcontact.analysis", "lubcontact.compare", "lubcontact.drag_check",
           "lubcontact.reversal", "lubcontact.reversal.cli", "lubcontact.reversal.convergence",
           "lubcontact.reversal.fidelity", "lubcontact.reversal.report",
           "lubcontact.reversal.measure", "lubcontact.reversal.criteria",
           "lubcontact.reversal.significance"]

# 'import lammps' fails whatever is installed, as where python3-lammps is missing
SHIM = "import sys; sys.modules['lammps'] = None\n"


def run_without_lammps(code, *args):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [os.path.join(REPO, "python")] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
    return subprocess.run([sys.executable, "-c", SHIM + code, *args], env=env,
                          capture_output=True, text=True)


def test_the_analysis_modules_import_without_lammps():
    done = run_without_lammps(
        "import importlib, sys\n"
        "for name in sys.argv[1:]:\n"
        "    importlib.import_module(name)\n"
        "import lubcontact\n"
        "try:\n"
        "    lubcontact.lammps()\n"
        "except ImportError:\n"
        "    print('lammps() needs lammps')\n", *MODULES)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "lammps() needs lammps"


def test_the_driver_help_runs_without_lammps():
    done = run_without_lammps("import sys; from lubcontact.reversal import cli; "
                              "sys.exit(cli.main(['--help']))")
    assert done.returncode == 0, done.stderr
    assert "--figure" in done.stdout
